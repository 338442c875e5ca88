// Orbit controller: inertia, limits, zoom and pan geometry, framing, and agreement with camera.cpp.
#include "vitrine/renderer/camera.h"
#include "vitrine/renderer/orbit_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace vitrine;
using namespace vitrine::render;

namespace {

asset::Bounds box(glm::vec3 lo, glm::vec3 hi) {
    asset::Bounds b;
    b.extend(lo);
    b.extend(hi);
    return b;
}

OrbitController make(const asset::Bounds& b, const OrbitSettings& s = {}) {
    auto c = OrbitController::create(b, s);
    EXPECT_TRUE(c.ok()) << c.message();
    OrbitController ctl = std::move(c).value();
    ctl.setViewport(1280, 960);
    return ctl;
}

GestureOutput flingOf(float azDegPerS, float elDegPerS, glm::vec2 panPxPerS) {
    GestureOutput g;
    g.fling = Fling{azDegPerS, elDegPerS, panPxPerS};
    return g;
}

const asset::Bounds kVase = box({-40, 0, -40}, {40, 180, 40}); // a tall object, mm

} // namespace

TEST(ViewerOrbit, inertiaFallsBelowOnePercentWithinTheStatedTime) {
    OrbitController c = make(kVase);
    c.apply(flingOf(200.0f, 0.0f, {300.0f, 0.0f}));
    const OrbitSettings s;
    const double settle = s.inertiaTimeConstantS * std::log(100.0); // 1.15 s, stated in the header
    double t = 0.0;
    const double dt = 1.0 / 60.0;
    bool halfwayStillMoving = false;
    while (t < settle) {
        c.update(dt);
        t += dt;
        if (std::abs(t - 0.5 * settle) < 0.5 * dt) halfwayStillMoving = c.velocity().azimuthDegPerS > 2.0f; // > 1 %
    }
    EXPECT_TRUE(halfwayStillMoving);
    EXPECT_LT(std::abs(c.velocity().azimuthDegPerS), 2.0f);  // < 1 % of 200 deg/s
    EXPECT_LT(glm::length(c.velocity().panPxPerS), 3.0f);   // < 1 % of 300 px/s
    for (int i = 0; i < 600; ++i) c.update(dt);
    EXPECT_FALSE(c.moving()); // and it comes to rest rather than creeping forever
}

TEST(ViewerOrbit, inertiaIsFrameRateIndependent) {
    OrbitController a = make(kVase), b = make(kVase);
    const float az0 = a.azimuthDeg(), el0 = a.elevationDeg();
    const glm::vec3 t0 = a.targetMm();
    for (OrbitController* c : {&a, &b}) c->apply(flingOf(100.0f, -20.0f, {40.0f, -25.0f}));
    for (int i = 0; i < 60; ++i) a.update(1.0 / 60.0);
    for (int i = 0; i < 144; ++i) b.update(1.0 / 144.0);
    const float da = a.azimuthDeg() - az0, db = b.azimuthDeg() - az0;
    // The closed form: v0 tau (1 - exp(-t / tau)).
    const float expected = 100.0f * 0.25f * (1.0f - std::exp(-1.0f / 0.25f));
    EXPECT_NEAR(da, expected, 0.01f * expected);
    EXPECT_NEAR(db, da, 0.01f * std::abs(da));
    const float ea = a.elevationDeg() - el0, eb = b.elevationDeg() - el0;
    EXPECT_NEAR(eb, ea, 0.01f * std::abs(ea));
    const float pa = glm::length(a.targetMm() - t0), pb = glm::length(b.targetMm() - t0);
    EXPECT_GT(pa, 1.0f);
    EXPECT_NEAR(pb, pa, 0.01f * pa);
}

TEST(ViewerOrbit, homeIsTheRenderersDefaultFramingAndProjectionAgreesWithCameraCpp) {
    OrbitController c = make(kVase);
    SceneFraming f;
    f.sourcePath = "vase";
    f.bounds = kVase;
    CameraSpec def;
    def.kind = CameraSpec::Kind::Orbit; // automatic distance, bounds centre
    const float aspect = 1280.0f / 960.0f;
    auto ref = resolveCamera(f, def, aspect);
    auto mine = resolveCamera(f, c.cameraSpec(), aspect);
    ASSERT_TRUE(ref.ok() && mine.ok());
    EXPECT_LT(glm::length(ref->position - mine->position), 1e-6f); // metres
    EXPECT_LT(glm::length(c.eyeMm() * kMmToMetres - ref->position), 1e-6f);
    // project() is the renderer's pinhole: compare on points of the vase after an orbit, a pan and an
    // off-centre zoom have moved the target (camera.cpp orbits CameraSpec::targetMm).
    c.orbit(37.0f, 20.0f);
    c.pan({-120.0f, 45.0f});
    c.zoomAt(1.7f, {300.0f, 700.0f});
    ASSERT_GT(glm::length(c.targetMm() - kVase.center()), 5.0f);
    auto cam = resolveCamera(f, c.cameraSpec(), aspect);
    ASSERT_TRUE(cam.ok());
    EXPECT_LT(glm::length(c.eyeMm() * kMmToMetres - cam->position), 1e-6f);
    for (glm::vec3 p : {glm::vec3(0, 0, 0), glm::vec3(40, 180, -40), glm::vec3(-40, 90, 40), glm::vec3(10, 30, 20)}) {
        const glm::vec4 clip = cam->projection * cam->view * glm::vec4(p * kMmToMetres, 1.0f);
        const glm::vec2 ndc = glm::vec2(clip) / clip.w; // Vulkan: y down
        const glm::vec2 px{(ndc.x + 1.0f) * 0.5f * 1280.0f, (ndc.y + 1.0f) * 0.5f * 960.0f};
        const auto q = c.project(p);
        ASSERT_TRUE(q);
        EXPECT_LT(glm::length(*q - px), 0.02f) << p.x << "," << p.y << "," << p.z;
    }
}

TEST(ViewerOrbit, pickingRayAndEasingAgreeWithTheProjectionAndTheFrameRate) {
    OrbitController c = make(kVase);
    c.orbit(-50.0f, 25.0f);
    const glm::vec2 px{250.0f, 800.0f};
    const auto ray = c.rayThrough(px);
    for (float s : {50.0f, 300.0f, 900.0f}) {
        const auto q = c.project(ray.originMm + s * ray.direction);
        ASSERT_TRUE(q);
        EXPECT_LT(glm::length(*q - px), 0.02f) << s;
    }
    // The framing animation, like inertia, is integrated exactly: 60 Hz and 144 Hz agree.
    OrbitController a = c, b = c;
    a.framePoint({30, 160, -20});
    b.framePoint({30, 160, -20});
    for (int i = 0; i < 15; ++i) a.update(1.0 / 60.0);
    for (int i = 0; i < 36; ++i) b.update(1.0 / 144.0);
    EXPECT_TRUE(a.animating());
    const float moved = glm::length(a.targetMm() - c.targetMm());
    EXPECT_GT(moved, 10.0f);
    EXPECT_LT(glm::length(a.targetMm() - b.targetMm()), 0.01f * moved);
    EXPECT_NEAR(a.distanceMm(), b.distanceMm(), 0.01f * std::abs(a.distanceMm() - c.distanceMm()));
}

TEST(ViewerOrbit, panMovesTheContentWithTheFingers) {
    OrbitController c = make(kVase);
    c.orbit(30.0f, 10.0f);
    const glm::vec2 at{700, 400};
    const glm::vec3 p = c.pointOnTargetPlane(at);
    c.pan({50.0f, -30.0f});
    const auto q = c.project(p);
    ASSERT_TRUE(q);
    EXPECT_LT(glm::length(*q - (at + glm::vec2(50.0f, -30.0f))), 0.05f);
}

TEST(ViewerOrbit, limitsHoldUnderExtremeInput) {
    OrbitController c = make(kVase);
    const float R = c.boundingRadiusMm() * OrbitSettings{}.minDistanceFactor;
    auto check = [&](const char* what) {
        for (float v : {c.azimuthDeg(), c.elevationDeg(), c.distanceMm(), c.targetMm().x, c.targetMm().y, c.targetMm().z})
            ASSERT_TRUE(std::isfinite(v)) << what;
        ASSERT_GE(c.elevationDeg(), -85.0f) << what;
        ASSERT_LE(c.elevationDeg(), 85.0f) << what;
        ASSERT_GT(c.azimuthDeg(), -180.0f) << what;
        ASSERT_LE(c.azimuthDeg(), 180.0f) << what;
        // The whole grown bounding sphere stays in front of the eye: the near plane cannot cut the object.
        const glm::vec3 forward = glm::normalize(c.targetMm() - c.eyeMm());
        ASSERT_GE(glm::dot(c.boundsCentreMm() - c.eyeMm(), forward), R * (1.0f - 1e-4f)) << what;
        ASSERT_LE(c.distanceMm(), c.maxDistanceMm() * (1.0f + 1e-4f)) << what;
        const glm::vec3 grow(0.1f * 2.0f * c.boundingRadiusMm() + 1e-3f);
        ASSERT_TRUE(glm::all(glm::greaterThanEqual(c.targetMm(), kVase.min - grow)) &&
                    glm::all(glm::lessThanEqual(c.targetMm(), kVase.max + grow)))
            << what;
        ASSERT_LE(glm::length(c.targetMm() - c.boundsCentreMm()), c.boundingRadiusMm() * (1.0f + 1e-5f)) << what;
        // camera.cpp's near and far planes for this spec hold every corner of the object.
        SceneFraming f;
        f.sourcePath = "vase";
        f.bounds = kVase;
        auto cam = resolveCamera(f, c.cameraSpec(), 4.0f / 3.0f);
        ASSERT_TRUE(cam.ok()) << what;
        for (int k = 0; k < 8; ++k) {
            const glm::vec3 p{k & 1 ? kVase.max.x : kVase.min.x, k & 2 ? kVase.max.y : kVase.min.y, k & 4 ? kVase.max.z : kVase.min.z};
            const glm::vec4 clip = cam->projection * cam->view * glm::vec4(p * kMmToMetres, 1.0f);
            ASSERT_GT(clip.w, 0.0f) << what;
            ASSERT_GE(clip.z / clip.w, -1e-4f) << what << " corner " << k << " in front of the near plane";
            ASSERT_LE(clip.z / clip.w, 1.0f + 1e-4f) << what << " corner " << k << " beyond the far plane";
        }
    };
    for (int i = 0; i < 50; ++i) c.zoomAt(1e6f, {0.0f, 0.0f});
    check("zoom in");
    EXPECT_NEAR(c.distanceMm(), c.minDistanceMm(), 1e-3f * c.distanceMm());
    c.zoomAt(1e-6f, {640, 480});
    check("zoom out");
    EXPECT_NEAR(c.distanceMm(), c.maxDistanceMm(), 1e-3f * c.distanceMm());
    c.orbit(0.0f, 1e7f);
    check("orbit up");
    EXPECT_EQ(c.elevationDeg(), 85.0f);
    c.orbit(1e9f, -1e9f);
    check("orbit down");
    EXPECT_EQ(c.elevationDeg(), -85.0f);
    c.pan({1e9f, -1e9f});
    check("pan");
    const float nan = std::nanf(""), inf = std::numeric_limits<float>::infinity();
    c.orbit(nan, 1.0f);
    c.pan({inf, 0.0f});
    c.zoomAt(nan, {1, 1});
    c.zoomAt(2.0f, {nan, 0});
    c.zoomAt(-1.0f, {0, 0});
    c.framePoint({nan, 0, 0});
    c.update(nan);
    c.update(-1.0);
    check("non-finite");

    // A long random storm of gestures and flings, integrated at uneven frame times.
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 3000; ++i) {
        GestureOutput g;
        g.azimuthDeg = 500.0f * u(rng);
        g.elevationDeg = 500.0f * u(rng);
        g.panPx = {5000.0f * u(rng), 5000.0f * u(rng)};
        g.zoom = std::pow(10.0f, 3.0f * u(rng));
        g.zoomCentrePx = {1280.0f * (0.5f + u(rng)), 960.0f * (0.5f + u(rng))};
        if (i % 7 == 0) g.fling = Fling{1e4f * u(rng), 1e4f * u(rng), {1e5f * u(rng), 1e5f * u(rng)}};
        if (i % 97 == 0) c.framePoint(c.pointOnTargetPlane({640.0f + 600.0f * u(rng), 480.0f + 400.0f * u(rng)}));
        if (i % 3 == 0) c.apply(g);
        if (i % 211 == 0) c.setViewport(i % 2 ? 0 : 200 + i, 100 + i / 3); // minimise and odd aspects
        c.update(0.001 + 0.05 * (0.5 + 0.5 * u(rng)));
        check("storm");
    }
}

TEST(ViewerOrbit, framePointCentresThePointAndHomeEasesBack) {
    OrbitController c = make(kVase);
    const glm::vec3 p{20, 150, 30};
    const float d0 = c.distanceMm();
    c.framePoint(p);
    EXPECT_TRUE(c.animating());
    // The ease constant is 0.2 s: after 4.6 tau (0.92 s) the remaining offset is under 1 %.
    for (int i = 0; i < 56; ++i) c.update(1.0 / 60.0);
    EXPECT_LT(glm::length(c.targetMm() - p), 0.01f * glm::length(p - glm::vec3(0, 90, 0)));
    for (int i = 0; i < 120; ++i) c.update(1.0 / 60.0);
    EXPECT_FALSE(c.animating());
    EXPECT_LT(glm::length(c.targetMm() - p), 1e-3f);
    EXPECT_NEAR(c.distanceMm(), 0.5f * d0, 1e-3f * d0);
    const auto q = c.project(p);
    ASSERT_TRUE(q);
    EXPECT_LT(glm::length(*q - glm::vec2(640, 480)), 0.01f);

    // Input during the animation wins over it.
    c.framePoint(glm::vec3(0, 90, 0));
    GestureOutput drag;
    drag.grabbed = true;
    drag.azimuthDeg = 5.0f;
    c.apply(drag);
    EXPECT_FALSE(c.animating());

    // Three-finger reset: eases back to home the short way round.
    c.orbit(170.0f, 30.0f);
    GestureOutput reset;
    reset.reset = true;
    c.apply(reset);
    float maxAbsAz = 0.0f;
    for (int i = 0; i < 150; ++i) { // the animation ends by 11.5 tau = 2.3 s
        c.update(1.0 / 60.0);
        maxAbsAz = std::max(maxAbsAz, std::abs(c.azimuthDeg()));
    }
    EXPECT_FALSE(c.animating());
    EXPECT_NEAR(c.azimuthDeg(), 0.0f, 1e-3f);
    EXPECT_NEAR(c.elevationDeg(), 15.0f, 1e-3f);
    EXPECT_NEAR(c.distanceMm(), c.homeDistanceMm(), 1e-3f);
    EXPECT_LT(glm::length(c.targetMm() - kVase.center()), 1e-3f);
    EXPECT_LE(maxAbsAz, 175.0f + 1e-3f); // from 175 deg it went down, not round through 0 the long way
}

TEST(ViewerOrbit, createRejectsUnusableBoundsAndSettings) {
    EXPECT_FALSE(OrbitController::create(asset::Bounds{}).ok());
    const float nan = std::nanf("");
    asset::Bounds bad;
    bad.min = {0, 0, 0};
    bad.max = {nan, 1, 1};
    EXPECT_FALSE(OrbitController::create(bad).ok());
    OrbitSettings s;
    s.yfovDeg = 180.0f;
    auto r = OrbitController::create(kVase, s);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("field of view"), std::string::npos);
    s = {};
    s.maxElevationDeg = 90.0f;
    EXPECT_FALSE(OrbitController::create(kVase, s).ok());
    s = {};
    s.inertiaTimeConstantS = 0.0f;
    EXPECT_FALSE(OrbitController::create(kVase, s).ok());
    s = {};
    s.minDistanceFactor = 0.5f;
    EXPECT_FALSE(OrbitController::create(kVase, s).ok());
}
