// The CPU sampler of base colour textures (master/base_colour.h), shared by the master's vertex colours and
// the baker's diffuse from a textured scan: exact sRGB decoding, bilinear filtering with the sampler's wrap
// modes applied to each texel index (glTF 2.0 §3.8.4.3; OpenGL 4.6 §8.14.2), KHR_texture_transform.
#include "vitrine/colour.h"
#include "vitrine/pipeline/master/base_colour.h"

#include <gtest/gtest.h>

namespace vitrine::pipeline::master {
namespace {

// A w x 1 RGB8 image with the given codes (grey texels), behind material 0's base colour texture.
asset::Scene strip(std::vector<std::uint8_t> codes, asset::Wrap wrapS, PixelType type = PixelType::U8) {
    asset::Scene s;
    ImageData im(int(codes.size()), 1, 3, type);
    for (int x = 0; x < im.width; ++x)
        for (int c = 0; c < 3; ++c) im.set(x, 0, c, float(codes[size_t(x)]) / 255.0f);
    s.images.push_back(im);
    asset::Sampler sampler;
    sampler.wrapS = wrapS;
    s.samplers.push_back(sampler);
    s.textures.push_back({0, 0});
    asset::Material m;
    m.baseColorTexture.texture = 0;
    m.baseColorFactor = glm::vec4(0.5f); // not applied by sample()
    s.materials.push_back(m);
    return s;
}

float at(const asset::Scene& s, float u) { return BaseColourMap::of(s, s.materials[0])->sample({u, 0.5f}).r; }

TEST(BaseColour, texelCentresDecodeExactlyPerIec61966) {
    for (PixelType t : {PixelType::U8, PixelType::U16}) {
        const asset::Scene s = strip({10, 128, 200, 255}, asset::Wrap::ClampToEdge, t);
        EXPECT_NEAR(at(s, 0.125f), colour::srgbDecode(10.0 / 255.0), 1e-6);  // the linear segment (code 10 < 0.04045 x 255)
        EXPECT_NEAR(at(s, 0.375f), colour::srgbDecode(128.0 / 255.0), 1e-6); // 0.2158, not 128/255 nor 0.502^2.2 = 0.2195
        EXPECT_NEAR(at(s, 0.625f), colour::srgbDecode(200.0 / 255.0), 1e-6);
        // Halfway between two texels: the mean of the decoded values, not the decoded mean.
        EXPECT_NEAR(at(s, 0.25f), 0.5 * (colour::srgbDecode(10.0 / 255.0) + colour::srgbDecode(128.0 / 255.0)), 1e-6);
    }
}

TEST(BaseColour, wrapModesApplyToEachTexelIndex) {
    // Two texels, black and white. At u = 0 the filter straddles the left border.
    const asset::Scene repeat = strip({0, 255}, asset::Wrap::Repeat), clamp = strip({0, 255}, asset::Wrap::ClampToEdge),
                       mirrored = strip({0, 255}, asset::Wrap::MirroredRepeat);
    EXPECT_NEAR(at(repeat, 0.0f), 0.5f, 1e-6f);  // black and the wrapped-around white
    EXPECT_NEAR(at(clamp, 0.0f), 0.0f, 1e-6f);   // black twice
    EXPECT_NEAR(at(mirrored, 0.0f), 0.0f, 1e-6f); // black and its mirror image
    // u in [1, 2]: repeat starts again with black; mirrored repeat runs backwards from white.
    EXPECT_NEAR(at(repeat, 1.25f), 0.0f, 1e-6f);
    EXPECT_NEAR(at(mirrored, 1.25f), 1.0f, 1e-6f);
    EXPECT_NEAR(at(mirrored, 1.75f), 0.0f, 1e-6f);
    // Far outside [0, 1].
    EXPECT_NEAR(at(repeat, 1000.25f), 0.0f, 1e-6f);
    EXPECT_NEAR(at(repeat, -3.75f), 0.0f, 1e-6f);
    EXPECT_NEAR(at(mirrored, -0.25f), 0.0f, 1e-6f); // mirror of 0.25
    EXPECT_NEAR(at(clamp, 3.25f), 1.0f, 1e-6f);
    EXPECT_NEAR(at(clamp, -1e9f), 0.0f, 1e-6f);
}

TEST(BaseColour, textureTransformAndTheFactorAndGreyImages) {
    asset::Scene s = strip({0, 255}, asset::Wrap::ClampToEdge);
    s.materials[0].baseColorTexture.transform.offset = {0.5f, 0.0f}; // KHR_texture_transform
    EXPECT_NEAR(at(s, 0.25f), 1.0f, 1e-6f);
    EXPECT_EQ(baseColourFactor(s.materials[0]), glm::vec4(0.5f));
    // A grey image repeats its channel; alpha defaults to 1.
    ImageData grey(1, 1, 1, PixelType::U8);
    grey.set(0, 0, 0, 128.0f / 255.0f);
    s.images[0] = grey;
    const glm::vec4 c = BaseColourMap::of(s, s.materials[0])->sample({0.5f, 0.5f});
    EXPECT_NEAR(c.g, colour::srgbDecode(128.0 / 255.0), 1e-6);
    EXPECT_NEAR(c.b, c.r, 1e-7);
    EXPECT_EQ(c.a, 1.0f);
    // No texture, or one without an image: nothing to sample.
    s.textures[0].image = 5;
    EXPECT_FALSE(BaseColourMap::of(s, s.materials[0]));
    s.materials[0].baseColorTexture.texture = -1;
    EXPECT_FALSE(BaseColourMap::of(s, s.materials[0]));
}

} // namespace
} // namespace vitrine::pipeline::master
