// Spot lights cast soft shadows through a perspective shadow map (renderer/shadow_caster.h).
#include "golden.h"
#include "floor_shadow.h"
#include "render_fixture.h"
#include "scenes.h"

#include "vitrine/colour.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>

using namespace vitrine;
using namespace vitrine::render;

namespace {

class SpotShadow : public test::RenderFixture {};

// A 400 mm grey floor (z = 0), a 40 mm occluder quad 100 mm above it (centred at x = occluderX), and a spot light `heightMm` above
// the floor at x = 100 mm, shining straight down (-Z) with an inner/outer cone (degrees), `cd` candela.
asset::Scene spotScene(float cd, float heightMm = 500.0f, float innerDeg = 30.0f, float outerDeg = 40.0f, float occluderX = 0.0f) {
    asset::Scene s;
    test::addObject(s, test::quad(400.0f, glm::vec3(0)), test::lambertian(glm::vec3(0.5f)));
    test::addObject(s, test::quad(40.0f, glm::vec3(occluderX, 0, 100.0f)), test::lambertian(glm::vec3(0.9f)));
    asset::Light l;
    l.type = asset::Light::Type::Spot;
    l.intensity = cd;
    l.innerConeAngle = glm::radians(innerDeg);
    l.outerConeAngle = glm::radians(outerDeg);
    s.lights.push_back(l);
    asset::Node n;
    n.light = 0;
    n.local = glm::translate(glm::mat4(1.0f), glm::vec3(100.0f, 0.0f, heightMm)); // shines along local -Z
    s.nodes.push_back(n);
    s.roots.push_back(int(s.nodes.size()) - 1);
    test::addOrthoCamera(s, 100.0f);
    return s;
}

} // namespace

TEST_F(SpotShadow, spotLightCastsTheOccludersPerspectiveShadow) {
    // The occluder's span x in [-20, 20] mm projects from the light (x = 100, 400 mm above it) onto
    // the floor as 100 + (x - 100) * 500 / 400: [-50, 0]. Beyond the occluder's own edge, x in
    // [-50, -20] is shadowed floor; the floor outside is lit by I cos(theta) / d^2 (inverse square).
    const float cd = 0.5f;
    const ImageData img = render(spotScene(cd), test::floorTopView());
    ASSERT_FALSE(img.empty());
    test::expectOccluderShadow(img, cd);
}

TEST_F(SpotShadow, spotShadowMatchesGolden) {
    RenderSettings r = test::floorTopView();
    r.width = r.height = 160;
    r.environment.kind = EnvironmentSpec::Kind::Uniform;
    r.environment.radiance = glm::vec3(0.02f);
    // Lower and narrower than above, so that the cone's soft edge is in view; the occluder at x = 70 mm
    // throws its shadow onto x in [25, 85] mm.
    EXPECT_TRUE(test::matchesGolden("spot_shadow", render(spotScene(0.25f, 300.0f, 12.0f, 22.0f, 70.0f), r)));
}
