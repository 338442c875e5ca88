// meshFromScene keeps a textured scan's colours: the base colour texture is sampled at every vertex, in
// linear light, times COLOR_0 and the base colour factor (tri_mesh.h, primitiveColours).
#include "vitrine/colour.h"
#include "vitrine/pipeline/master/tri_mesh.h"

#include <gtest/gtest.h>

namespace vitrine::pipeline::master {
namespace {

// A 2x2-texel sRGB image: left column sRGB 255,0,0 and 128,128,128; right column 0,0,255.
asset::Scene texturedQuad() {
    asset::Primitive p;
    p.positions = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}};
    p.uv0 = {{0.25f, 0.25f}, {0.75f, 0.25f}, {0.75f, 0.75f}, {0.25f, 0.75f}}; // texel centres
    p.indices = {0, 1, 2, 0, 2, 3};
    p.material = 0;
    asset::Scene s = asset::sceneFromPrimitive(p, "quad", "quad.gltf");
    ImageData im(2, 2, 3, PixelType::U8);
    const float texels[2][2][3] = {{{1, 0, 0}, {0, 0, 1}}, {{128 / 255.f, 128 / 255.f, 128 / 255.f}, {0, 0, 1}}};
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x)
            for (int c = 0; c < 3; ++c) im.set(x, y, c, texels[y][x][c]);
    s.images.push_back(im);
    s.textures.push_back({0, -1});
    asset::Material m;
    m.baseColorTexture.texture = 0;
    m.baseColorFactor = glm::vec4(1.0f, 1.0f, 1.0f, 1.0f);
    s.materials.push_back(m);
    return s;
}

TEST(SceneColours, aTexturedScanBecomesVertexColouredInLinearLight) {
    asset::Scene s = texturedQuad();
    auto m = meshFromScene(s);
    ASSERT_TRUE(m) << m.message();
    ASSERT_TRUE(m->hasColors());
    EXPECT_NEAR(m->colors[0].r, 1.0f, 1e-6f);
    EXPECT_NEAR(m->colors[1].b, 1.0f, 1e-6f);
    EXPECT_NEAR(m->colors[1].r, 0.0f, 1e-6f);
    // sRGB 128 decodes to 0.2158 (IEC 61966-2-1), not 0.502.
    EXPECT_NEAR(m->colors[3].g, float(colour::srgbDecode(128.0 / 255.0)), 1e-5f);

    // COLOR_0 and the factor multiply in; the specular-glossiness diffuse texture is used the same way.
    s.meshes[0].primitives[0].colors.assign(4, glm::vec4(0.5f, 1.0f, 1.0f, 1.0f));
    s.materials[0].baseColorFactor = glm::vec4(0.5f, 1.0f, 1.0f, 1.0f);
    m = meshFromScene(s);
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->colors[0].r, 0.25f, 1e-6f);
    s.meshes[0].primitives[0].colors.clear();
    s.materials[0].workflow = asset::Workflow::SpecularGlossiness;
    s.materials[0].diffuseTexture = s.materials[0].baseColorTexture;
    s.materials[0].diffuseFactor = glm::vec4(1.0f);
    m = meshFromScene(s);
    ASSERT_TRUE(m);
    EXPECT_NEAR(m->colors[1].b, 1.0f, 1e-6f);
}

TEST(SceneColours, untexturedScansStayUncolouredAndMixedScenesGetTheFactor) {
    asset::Scene s = texturedQuad();
    s.meshes[0].primitives[0].uv0.clear(); // a texture it cannot sample: no colour information
    auto m = meshFromScene(s);
    ASSERT_TRUE(m);
    EXPECT_FALSE(m->hasColors());

    // Two primitives, one textured, one plain with a red factor: the plain one is coloured by its factor.
    asset::Scene t = texturedQuad();
    asset::Primitive plain = t.meshes[0].primitives[0];
    plain.uv0.clear();
    plain.material = 1;
    for (auto& q : plain.positions) q.z += 5.0f;
    t.meshes[0].primitives.push_back(plain);
    asset::Material red;
    red.baseColorFactor = glm::vec4(0.8f, 0.1f, 0.1f, 1.0f);
    t.materials.push_back(red);
    m = meshFromScene(t);
    ASSERT_TRUE(m);
    ASSERT_TRUE(m->hasColors());
    EXPECT_NEAR(m->colors[5].r, 0.8f, 1e-6f);
    EXPECT_NEAR(m->colors[5].g, 0.1f, 1e-6f);
}

} // namespace
} // namespace vitrine::pipeline::master
