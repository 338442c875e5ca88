// Gesture recogniser driven by synthetic touch and mouse sequences.
#include "vitrine/renderer/gestures.h"
#include "vitrine/renderer/orbit_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace vitrine;
using namespace vitrine::render;

namespace {

constexpr float kPi = 3.14159265358979f;

TouchEvent ev(int id, TouchPhase phase, float x, float y, double t) { return TouchEvent{id, phase, {x, y}, t}; }

// Moves the fingers from `from` to `to` in `steps` equal steps over `seconds`, one event per finger per
// step (fingers interleaved, as XInput2 delivers them), starting at time t0. Returns the end time.
double moveFingers(GestureRecognizer& g, const std::vector<glm::vec2>& from, const std::vector<glm::vec2>& to, int steps,
                   double t0, double seconds) {
    for (int s = 1; s <= steps; ++s) {
        const float a = float(s) / float(steps);
        const double t = t0 + seconds * s / steps;
        for (size_t i = 0; i < from.size(); ++i) {
            const glm::vec2 p = from[i] + a * (to[i] - from[i]);
            g.touch(ev(int(i), TouchPhase::Move, p.x, p.y, t));
        }
    }
    return t0 + seconds;
}

void down(GestureRecognizer& g, const std::vector<glm::vec2>& at, double t) {
    for (size_t i = 0; i < at.size(); ++i) g.touch(ev(int(i), TouchPhase::Down, at[i].x, at[i].y, t));
}
void up(GestureRecognizer& g, const std::vector<glm::vec2>& at, double t) {
    for (size_t i = 0; i < at.size(); ++i) g.touch(ev(int(i), TouchPhase::Up, at[i].x, at[i].y, t));
}

void tap(GestureRecognizer& g, glm::vec2 at, double t, double duration = 0.08) {
    g.touch(ev(7, TouchPhase::Down, at.x, at.y, t));
    g.touch(ev(7, TouchPhase::Up, at.x, at.y, t + duration));
}

asset::Bounds cube(float sideMm) {
    asset::Bounds b;
    b.extend(glm::vec3(-0.5f * sideMm));
    b.extend(glm::vec3(0.5f * sideMm));
    return b;
}

} // namespace

TEST(ViewerGestures, oneFingerDragOrbitsByTheStatedDegreesPerPixel) {
    GestureRecognizer g;
    down(g, {{500, 400}}, 0.0);
    const double t = moveFingers(g, {{500, 400}}, {{600, 450}}, 10, 0.0, 0.5);
    up(g, {{600, 450}}, t);
    const GestureOutput o = g.take();
    // 0.3 deg per logical px: 100 px right turns the object right (azimuth -30), 50 px down shows the top.
    EXPECT_NEAR(o.azimuthDeg, -30.0f, 1e-3f);
    EXPECT_NEAR(o.elevationDeg, 15.0f, 1e-3f);
    EXPECT_EQ(o.panPx, glm::vec2(0.0f));
    EXPECT_EQ(o.zoom, 1.0f);
    EXPECT_FALSE(o.frameAtPx);
    EXPECT_TRUE(o.grabbed);
}

TEST(ViewerGestures, orbitIsTheSamePhysicalAngleOnAHighDpiScreen) {
    GestureSettings s;
    s.contentScale = 2.0f;
    GestureRecognizer g(s);
    down(g, {{500, 400}}, 0.0);
    const double t = moveFingers(g, {{500, 400}}, {{700, 400}}, 10, 0.0, 0.5); // 200 framebuffer px = 100 logical
    up(g, {{700, 400}}, t);
    EXPECT_NEAR(g.take().azimuthDeg, -30.0f, 1e-3f);
}

TEST(ViewerGestures, twoFingerParallelMovePansWithoutZoomOrTwist) {
    GestureRecognizer g;
    const std::vector<glm::vec2> a{{400, 400}, {600, 400}}, b{{450, 430}, {650, 430}};
    down(g, a, 0.0);
    const double t = moveFingers(g, a, b, 12, 0.0, 0.4);
    up(g, b, t);
    const GestureOutput o = g.take();
    EXPECT_NEAR(o.panPx.x, 50.0f, 1e-3f);
    EXPECT_NEAR(o.panPx.y, 30.0f, 1e-3f);
    EXPECT_NEAR(o.zoom, 1.0f, 1e-5f);
    EXPECT_NEAR(o.lightRotationDeg, 0.0f, 1e-3f);
    EXPECT_EQ(o.azimuthDeg, 0.0f); // the fingers left behind never orbit
    EXPECT_EQ(o.elevationDeg, 0.0f);
}

TEST(ViewerGestures, pinchApartZoomsByTwoAndThePointUnderThePinchCentreStaysPut) {
    auto ctl = OrbitController::create(cube(100.0f));
    ASSERT_TRUE(ctl.ok()) << ctl.message();
    ctl->setViewport(1280, 960);
    // An off-centre pinch whose fingers also drift: the target must move for the point to stay put.
    const glm::vec2 c0{820, 330}, c1{800, 360};
    const std::vector<glm::vec2> a{c0 + glm::vec2(-60, -20), c0 + glm::vec2(60, 20)};
    const std::vector<glm::vec2> b{c1 + glm::vec2(-120, -40), c1 + glm::vec2(120, 40)};
    const glm::vec3 under = ctl->pointOnTargetPlane(c0);

    GestureRecognizer g;
    down(g, a, 0.0);
    const double t = moveFingers(g, a, b, 15, 0.0, 0.5);
    up(g, b, t);
    const GestureOutput o = g.take();
    EXPECT_NEAR(o.zoom, 2.0f, 1e-4f);
    EXPECT_NEAR(o.lightRotationDeg, 0.0f, 1e-3f);

    const float d0 = ctl->distanceMm();
    ctl->apply(o);
    EXPECT_NEAR(ctl->distanceMm(), 0.5f * d0, 1e-3f * d0);
    const auto p = ctl->project(under);
    ASSERT_TRUE(p);
    EXPECT_LT(glm::length(*p - c1), 0.5f) << p->x << "," << p->y; // followed the fingers' centre
    EXPECT_GT(glm::length(ctl->targetMm() - ctl->boundsCentreMm()), 1.0f); // the target moved
}

TEST(ViewerGestures, twistOf30DegreesRotatesTheLight30Degrees) {
    for (TwistMode mode : {TwistMode::Light, TwistMode::Roll, TwistMode::Off}) {
        GestureSettings s;
        s.twist = mode;
        GestureRecognizer g(s);
        const glm::vec2 c{640, 480};
        auto at = [&](float deg) {
            // Counter-clockwise as the visitor sees it: screen y points down.
            const float r = deg * kPi / 180.0f;
            const glm::vec2 e{100.0f * std::cos(r), -100.0f * std::sin(r)};
            return std::vector<glm::vec2>{c - e, c + e};
        };
        down(g, at(0), 0.0);
        double t = 0.0;
        for (int i = 1; i <= 6; ++i) t = moveFingers(g, at(5.0f * float(i - 1)), at(5.0f * float(i)), 1, t, 0.05);
        up(g, at(30), t);
        const GestureOutput o = g.take();
        EXPECT_NEAR(o.lightRotationDeg, mode == TwistMode::Light ? 30.0f : 0.0f, 1e-2f);
        EXPECT_NEAR(o.rollDeg, mode == TwistMode::Roll ? 30.0f : 0.0f, 1e-2f);
        EXPECT_NEAR(o.zoom, 1.0f, 1e-4f);
        EXPECT_LT(glm::length(o.panPx), 1e-2f);
    }
}

TEST(ViewerGestures, motionWithinTheSlopIsATapNotADrag) {
    GestureRecognizer g;
    // 6 px of jitter (slop 10 px) within 0.1 s: a tap; the view does not move.
    g.touch(ev(0, TouchPhase::Down, 300, 300, 0.0));
    g.touch(ev(0, TouchPhase::Move, 304, 304, 0.05));
    g.touch(ev(0, TouchPhase::Up, 304, 304, 0.1));
    GestureOutput o = g.take();
    EXPECT_FALSE(o.hasMotion());
    tap(g, {302, 301}, 0.2); // and it counts towards a double tap
    o = g.take();
    ASSERT_TRUE(o.frameAtPx);

    // 15 px: a drag that applies all 15 px of motion and is no tap.
    GestureRecognizer d;
    d.touch(ev(0, TouchPhase::Down, 300, 300, 0.0));
    d.touch(ev(0, TouchPhase::Move, 315, 300, 0.05));
    d.touch(ev(0, TouchPhase::Up, 315, 300, 0.1));
    tap(d, {315, 300}, 0.2);
    o = d.take();
    EXPECT_NEAR(o.azimuthDeg, -15.0f * 0.3f, 1e-4f);
    EXPECT_FALSE(o.frameAtPx);

    // On a 2x screen the slop is 20 framebuffer px: 15 px is still a tap.
    GestureSettings s;
    s.contentScale = 2.0f;
    GestureRecognizer h(s);
    h.touch(ev(0, TouchPhase::Down, 300, 300, 0.0));
    h.touch(ev(0, TouchPhase::Move, 315, 300, 0.05));
    h.touch(ev(0, TouchPhase::Up, 315, 300, 0.1));
    EXPECT_FALSE(h.take().hasMotion());

    // A still finger held longer than the tap time is no tap either.
    GestureRecognizer l;
    tap(l, {300, 300}, 0.0, 0.5);
    tap(l, {300, 300}, 0.6);
    EXPECT_FALSE(l.take().frameAtPx);
}

TEST(ViewerGestures, doubleTapFramesOnlyWithinTheIntervalAndRadius) {
    {
        GestureRecognizer g;
        tap(g, {400, 300}, 0.0);
        tap(g, {410, 305}, 0.25); // 0.17 s after the first ended
        const GestureOutput o = g.take();
        ASSERT_TRUE(o.frameAtPx);
        EXPECT_EQ(*o.frameAtPx, glm::vec2(410, 305));
    }
    {
        GestureRecognizer g;
        tap(g, {400, 300}, 0.0);
        tap(g, {400, 300}, 0.5); // 0.42 s > 0.3 s
        EXPECT_FALSE(g.take().frameAtPx);
    }
    {
        GestureRecognizer g;
        tap(g, {400, 300}, 0.0);
        tap(g, {500, 300}, 0.2); // 100 px > 40 px apart
        EXPECT_FALSE(g.take().frameAtPx);
    }
    {
        GestureRecognizer g; // a triple tap frames once, the third tap starts a new pair
        tap(g, {400, 300}, 0.0);
        tap(g, {400, 300}, 0.2);
        tap(g, {400, 300}, 0.4);
        EXPECT_TRUE(g.take().frameAtPx);
        tap(g, {400, 300}, 0.6);
        EXPECT_TRUE(g.take().frameAtPx);
    }
}

TEST(ViewerGestures, threeFingerTapResetsAndAThreeFingerDragDoesNot) {
    const std::vector<glm::vec2> f{{300, 300}, {400, 320}, {500, 300}};
    GestureRecognizer g;
    down(g, f, 0.0);
    up(g, f, 0.15);
    GestureOutput o = g.take();
    EXPECT_TRUE(o.reset);
    EXPECT_FALSE(o.hasMotion());

    const std::vector<glm::vec2> m{{300, 380}, {400, 400}, {500, 380}};
    down(g, f, 1.0);
    const double t = moveFingers(g, f, m, 4, 1.0, 0.1);
    up(g, m, t);
    o = g.take();
    EXPECT_FALSE(o.reset);
    EXPECT_FALSE(o.hasMotion()); // three fingers have no continuous gesture

    down(g, {{300, 300}, {400, 300}}, 2.0); // two-finger tap: nothing
    up(g, {{300, 300}, {400, 300}}, 2.1);
    o = g.take();
    EXPECT_FALSE(o.reset);
    EXPECT_FALSE(o.frameAtPx);
}

TEST(ViewerGestures, mouseDragsWheelAndDoubleClickMatchTheTouchGestures) {
    GestureRecognizer g;
    g.mouseMove({100, 100}, 0.0);
    g.mouseButton(MouseButton::Left, true, {100, 100}, 0.0);
    for (int i = 1; i <= 10; ++i) g.mouseMove({100.0f + 10.0f * float(i), 100.0f - 5.0f * float(i)}, 0.02 * i);
    g.mouseButton(MouseButton::Left, false, {200, 50}, 0.2);
    GestureOutput o = g.take();
    EXPECT_NEAR(o.azimuthDeg, -30.0f, 1e-3f);
    EXPECT_NEAR(o.elevationDeg, -15.0f, 1e-3f);

    for (MouseButton b : {MouseButton::Right, MouseButton::Middle}) {
        g.mouseButton(b, true, {200, 50}, 1.0);
        g.mouseMove({230, 90}, 1.1);
        g.mouseButton(b, false, {240, 100}, 1.2);
        o = g.take();
        EXPECT_NEAR(o.panPx.x, 40.0f, 1e-4f);
        EXPECT_NEAR(o.panPx.y, 50.0f, 1e-4f);
        EXPECT_EQ(o.azimuthDeg, 0.0f);
    }

    // Two wheel notches at the cursor: zoom 1.15^2 about it; the controller keeps that point put.
    auto ctl = OrbitController::create(cube(100.0f));
    ASSERT_TRUE(ctl.ok());
    ctl->setViewport(1280, 960);
    const glm::vec2 cursor{1000, 200};
    const glm::vec3 under = ctl->pointOnTargetPlane(cursor);
    g.wheel(1.0f, cursor, 2.0);
    g.wheel(1.0f, cursor, 2.05);
    o = g.take();
    EXPECT_NEAR(o.zoom, 1.15f * 1.15f, 1e-5f);
    ctl->apply(o);
    const auto p = ctl->project(under);
    ASSERT_TRUE(p);
    EXPECT_LT(glm::length(*p - cursor), 0.5f);

    // A double click frames; two slow clicks do not.
    g.mouseButton(MouseButton::Left, true, {640, 480}, 3.0);
    g.mouseButton(MouseButton::Left, false, {640, 480}, 3.08);
    g.mouseButton(MouseButton::Left, true, {641, 480}, 3.2);
    g.mouseButton(MouseButton::Left, false, {641, 480}, 3.28);
    o = g.take();
    ASSERT_TRUE(o.frameAtPx);
    EXPECT_EQ(*o.frameAtPx, glm::vec2(641, 480));
    g.mouseButton(MouseButton::Left, true, {640, 480}, 4.0);
    g.mouseButton(MouseButton::Left, false, {640, 480}, 4.08);
    g.mouseButton(MouseButton::Left, true, {640, 480}, 4.6);
    g.mouseButton(MouseButton::Left, false, {640, 480}, 4.68);
    EXPECT_FALSE(g.take().frameAtPx);
}

TEST(ViewerGestures, releasingAMovingFingerFlingsAndARestingOneDoesNot) {
    GestureRecognizer g;
    // 1000 px/s to the right, sampled at 120 Hz, released while moving.
    down(g, {{100, 400}}, 0.0);
    const double t = moveFingers(g, {{100, 400}}, {{400, 400}}, 36, 0.0, 0.3);
    up(g, {{400, 400}}, t);
    GestureOutput o = g.take();
    ASSERT_TRUE(o.fling);
    EXPECT_NEAR(o.fling->azimuthDegPerS, -300.0f, 3.0f); // 1000 px/s * 0.3 deg/px, within 1 %
    EXPECT_NEAR(o.fling->elevationDegPerS, 0.0f, 1e-3f);

    // The same drag, then 0.2 s at rest before lifting: no fling.
    down(g, {{100, 400}}, 1.0);
    moveFingers(g, {{100, 400}}, {{400, 400}}, 36, 1.0, 0.3);
    up(g, {{400, 400}}, 1.5);
    o = g.take();
    EXPECT_FALSE(o.fling);

    // Two fingers released while panning fling the pan.
    const std::vector<glm::vec2> a{{300, 300}, {500, 300}}, b{{300, 420}, {500, 420}};
    down(g, a, 2.0);
    const double t2 = moveFingers(g, a, b, 24, 2.0, 0.2);
    up(g, b, t2);
    o = g.take();
    ASSERT_TRUE(o.fling);
    EXPECT_NEAR(o.fling->panPxPerS.y, 600.0f, 6.0f);
    EXPECT_EQ(o.fling->azimuthDegPerS, 0.0f);
}

TEST(ViewerGestures, nonFiniteAndInconsistentEventsAreIgnored) {
    GestureRecognizer g;
    const float nan = std::nanf("");
    g.touch(ev(0, TouchPhase::Down, 100, 100, 0.0));
    g.touch(ev(0, TouchPhase::Move, nan, 100, 0.1));
    g.touch(ev(0, TouchPhase::Move, 200, 100, std::numeric_limits<double>::infinity()));
    g.touch(ev(5, TouchPhase::Move, 900, 900, 0.1)); // never went down
    g.touch(ev(5, TouchPhase::Up, 900, 900, 0.1));
    g.touch(ev(0, TouchPhase::Down, 500, 500, 0.1)); // already down
    g.wheel(nan, {10, 10}, 0.1);
    g.wheel(1e30f, {10, 10}, 0.1);                   // clamped to 10 notches
    g.mouseMove({nan, nan}, 0.2);
    g.touch(ev(0, TouchPhase::Move, 150, 100, 0.2));
    g.touch(ev(0, TouchPhase::Up, 150, 100, 0.3));
    const GestureOutput o = g.take();
    for (float v : {o.azimuthDeg, o.elevationDeg, o.panPx.x, o.panPx.y, o.zoom, o.lightRotationDeg}) EXPECT_TRUE(std::isfinite(v));
    EXPECT_NEAR(o.azimuthDeg, -50.0f * 0.3f, 1e-4f);
    EXPECT_NEAR(o.zoom, std::pow(1.15f, 10.0f), 1e-2f);
    EXPECT_EQ(g.touchCount(), 0);
}
