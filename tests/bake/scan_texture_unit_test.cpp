// bake::ScanTexture and package::texturedScanReference on small scenes with known answers: the similarity
// into the master's frame, factor x COLOR_0 x texture, the search distance, untextured scenes, the dual-cell
// vertex colours, the evidence's reference scene.
#include "testsupport.h"

#include "vitrine/colour.h"
#include "vitrine/gltf_writer.h"
#include "vitrine/pipeline/bake/scan_texture.h"
#include "vitrine/pipeline/package/scan_colour.h"

#include <gtest/gtest.h>

#include <numbers>

using namespace vitrine;
using namespace vitrine::pipeline;

namespace {

// A 100 mm square in the z = 0 plane, uv (x, y) / 100 with v down the image, textured by a 2 x 1 image:
// left texel sRGB 64, right texel sRGB 200 (grey), clamped at the edges.
asset::Scene texturedSquare() {
    asset::Primitive p;
    p.positions = {{0, 0, 0}, {100, 0, 0}, {100, 100, 0}, {0, 100, 0}};
    p.normals.assign(4, {0, 0, 1});
    p.uv0 = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    p.indices = {0, 1, 2, 0, 2, 3};
    p.material = 0;
    asset::Scene s = asset::sceneFromPrimitive(p, "square", "square.glb");
    ImageData im(2, 1, 3, PixelType::U8);
    for (int c = 0; c < 3; ++c) im.set(0, 0, c, 64 / 255.0f), im.set(1, 0, c, 200 / 255.0f);
    s.images.push_back(im);
    asset::Sampler clamp;
    clamp.wrapS = clamp.wrapT = asset::Wrap::ClampToEdge;
    s.samplers.push_back(clamp);
    s.textures.push_back({0, 0});
    asset::Material m;
    m.name = "scan";
    m.metallicFactor = 0.3f, m.roughnessFactor = 0.9f;
    m.baseColorTexture.texture = 0;
    m.baseColorFactor = glm::vec4(0.5f, 1.0f, 1.0f, 1.0f);
    s.materials.push_back(m);
    return s;
}

const double kDark = colour::srgbDecode(64 / 255.0), kLight = colour::srgbDecode(200 / 255.0);

TEST(ScanTexture, coloursMasterPointsInTheMastersFrame) {
    // The master stage scaled by 2, turned 90 degrees about +Y and moved: the scan follows.
    master::Similarity t;
    t.scale = 2;
    t.rotation = glm::dmat3(glm::rotate(glm::dmat4(1.0), std::numbers::pi / 2, glm::dvec3(0, 1, 0)));
    t.translation = {10, 20, 30};
    auto texture = bake::ScanTexture::fromScene(texturedSquare(), t);
    ASSERT_TRUE(texture);
    // Scan point (25, 50, 0) (the left texel's centre, u = 0.25) and (75, 50, 0) (the right one's).
    const auto left = texture->colourNear(t.apply({25, 50, 0})), right = texture->colourNear(t.apply({75, 50, 0}));
    ASSERT_TRUE(left && right);
    EXPECT_NEAR(left->g, kDark, 1e-6);
    EXPECT_NEAR(right->g, kLight, 1e-6);
    EXPECT_NEAR(right->r, 0.5 * kLight, 1e-6); // the base colour factor
    // A point 1 mm off the surface takes the closest point's colour; one beyond the search distance none.
    EXPECT_NEAR(texture->colourNear(t.apply({75, 50, 1}))->g, kLight, 1e-6);
    EXPECT_FALSE(texture->colourNear(t.apply({75, 50, 100})));
    EXPECT_NEAR(texture->searchDistanceMm(), 0.05 * 2 * std::sqrt(2.0) * 100, 1e-9);
    // The SurfaceColour interface answers the same.
    EXPECT_NEAR(texture->at(0, 0.0f, 0.0f, t.apply({75, 50, 0}))->g, kLight, 1e-6);
}

TEST(ScanTexture, colour0MultipliesAndUntexturedScenesGiveNothing) {
    asset::Scene s = texturedSquare();
    s.meshes[0].primitives[0].colors.assign(4, glm::vec4(1.0f, 0.5f, 1.0f, 1.0f));
    auto texture = bake::ScanTexture::fromScene(s, {});
    ASSERT_TRUE(texture);
    EXPECT_NEAR(texture->colourNear({75, 50, 0})->g, 0.5 * kLight, 1e-6);
    s.materials[0].baseColorTexture.texture = -1;
    EXPECT_FALSE(bake::ScanTexture::fromScene(s, {}));
    s = texturedSquare();
    s.meshes[0].primitives[0].uv0.clear(); // a texture but no UVs to sample it with
    EXPECT_FALSE(bake::ScanTexture::fromScene(s, {}));
}

TEST(ScanTexture, vertexColoursAreDualCellMeans) {
    auto texture = bake::ScanTexture::fromScene(texturedSquare(), {});
    ASSERT_TRUE(texture);
    // A master strip across the square: x = 0, 50, 100. The two middle vertices' dual cells together are
    // point-symmetric about the centre (50, 50), and the clamped bilinear texture has g(x) + g(100 - x) =
    // dark + light, so the mean of their two colours is exactly the mean of dark and light.
    master::TriMesh m;
    m.positions = {{0, 0, 0}, {50, 0, 0}, {100, 0, 0}, {0, 100, 0}, {50, 100, 0}, {100, 100, 0}};
    m.faces = {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}};
    texture->colourVertices(m);
    ASSERT_TRUE(m.hasColors());
    EXPECT_NEAR(0.5 * (m.colors[1].g + m.colors[4].g), 0.5 * (kDark + kLight), 1e-4);
    EXPECT_LT(m.colors[0].g, m.colors[1].g);
    EXPECT_GT(m.colors[2].g, m.colors[1].g);
    EXPECT_NEAR(m.colors[0].g, kDark, 0.02); // mostly the clamped dark texel
    EXPECT_DOUBLE_EQ(texture->coverage(m), 1.0);
}

TEST(ScanTexture, evidenceReferenceKeepsTheTextureInTheMastersFrameAndMaterial) {
    const auto dir = test::scratchDir("scan_texture_reference");
    ASSERT_TRUE(writeGlb(dir / "square.glb", texturedSquare()));
    master::MasterResult m;
    m.scale.total.scale = 2;
    m.scale.total.translation = {1, 2, 3};
    auto none = package::texturedScanReference(dir / "square.glb", {}, m); // scanTextured false: nothing
    ASSERT_TRUE(none);
    EXPECT_FALSE(*none);
    m.scanTextured = true;
    auto ref = package::texturedScanReference(dir / "square.glb", {}, m);
    ASSERT_TRUE(ref) << ref.message();
    ASSERT_TRUE(*ref);
    const asset::Scene& s = **ref;
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].metallicFactor, 0.0f);
    EXPECT_EQ(s.materials[0].roughnessFactor, master::kScanRoughness);
    EXPECT_TRUE(s.materials[0].baseColorTexture.valid());
    EXPECT_EQ(s.materials[0].baseColorFactor, glm::vec4(0.5f, 1.0f, 1.0f, 1.0f));
    ASSERT_EQ(s.roots.size(), 1u);
    const glm::mat4& root = s.nodes[size_t(s.roots[0])].local;
    EXPECT_EQ(root[0][0], 2.0f);
    EXPECT_EQ(root[3], glm::vec4(1, 2, 3, 1));
}

} // namespace
