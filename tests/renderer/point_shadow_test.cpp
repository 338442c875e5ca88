// Point lights outside the scene's bounding sphere cast a shadow through a perspective map over the
// cone that holds the sphere (renderer/shadow_caster.h).
#include "golden.h"
#include "floor_shadow.h"
#include "render_fixture.h"
#include "scenes.h"

#include "vitrine/colour.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace vitrine;
using namespace vitrine::render;

namespace {

class PointShadow : public test::RenderFixture {};

// A 400 mm grey floor (z = 0), a 40 mm occluder quad 100 mm above it at x = occluderX, and a point
// light of `cd` candela at (100, 0, heightMm) mm.
asset::Scene pointScene(float cd, float heightMm, float occluderX = 0.0f) {
    asset::Scene s;
    test::addObject(s, test::quad(400.0f, glm::vec3(0)), test::lambertian(glm::vec3(0.5f)));
    test::addObject(s, test::quad(40.0f, glm::vec3(occluderX, 0, 100.0f)), test::lambertian(glm::vec3(0.9f)));
    asset::Light l;
    l.type = asset::Light::Type::Point;
    l.intensity = cd;
    s.lights.push_back(l);
    asset::Node n;
    n.light = 0;
    n.local = glm::translate(glm::mat4(1.0f), glm::vec3(100.0f, 0.0f, heightMm));
    s.nodes.push_back(n);
    s.roots.push_back(int(s.nodes.size()) - 1);
    test::addOrthoCamera(s, 100.0f);
    return s;
}

} // namespace

TEST_F(PointShadow, pointLightOutsideTheBoundsCastsTheOccludersShadow) {
    // The floor's bounding sphere (with the occluder) has a radius of about 290 mm around z = 50 mm; a
    // light 500 mm up is outside it. The occluder's span x in [-20, 20] mm projects from (100, 0, 500)
    // onto the floor as 100 + (x - 100) * 500 / 400: [-50, 0]. Lit floor: I cos(theta) / d^2.
    const float cd = 0.5f;
    const ImageData img = render(pointScene(cd, 500.0f), test::floorTopView());
    ASSERT_FALSE(img.empty());
    test::expectOccluderShadow(img, cd);
}

TEST_F(PointShadow, pointShadowMatchesGolden) {
    RenderSettings r = test::floorTopView();
    r.width = r.height = 160;
    r.environment.kind = EnvironmentSpec::Kind::Uniform;
    r.environment.radiance = glm::vec3(0.02f);
    EXPECT_TRUE(test::matchesGolden("point_shadow", render(pointScene(0.3f, 400.0f, 40.0f), r)));
}
