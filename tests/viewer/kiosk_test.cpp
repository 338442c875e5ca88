// Kiosk mode: idle turntable, return home, interruption by input, and no quitting by touch.
#include "vitrine/renderer/kiosk.h"
#include "vitrine/renderer/orbit_controller.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace vitrine;
using namespace vitrine::render;

namespace {

struct KioskRun {
    float rotation = 0.0f;
    int homeEvents = 0;
};

// Updates at `hz` from t0 (exclusive) to t1 (inclusive).
KioskRun runKiosk(Kiosk& k, double t0, double t1, double hz) {
    KioskRun r;
    const int n = int(std::lround((t1 - t0) * hz));
    for (int i = 1; i <= n; ++i) {
        const KioskOutput o = k.update(t0 + (t1 - t0) * i / n);
        r.rotation += o.azimuthDeltaDeg;
        r.homeEvents += o.returnHome ? 1 : 0;
    }
    return r;
}

} // namespace

TEST(ViewerKiosk, idleTurnsTheTurntableThenReturnsHomeThenTurnsAgain) {
    Kiosk k; // defaults: turntable after 20 s at 10 deg/s with a 2 s ramp, home after 90 s, 2.5 s pause
    KioskRun r = runKiosk(k, 0.0, 19.9, 60.0);
    EXPECT_EQ(k.state(), KioskState::Interactive);
    EXPECT_EQ(r.rotation, 0.0f);

    r = runKiosk(k, 19.9, 25.0, 60.0);
    EXPECT_EQ(k.state(), KioskState::Turntable);
    EXPECT_NEAR(r.rotation, 10.0f * (5.0f - 1.0f), 1e-3f); // 5 s in, the first 2 s at half speed on average
    EXPECT_EQ(r.homeEvents, 0);

    r = runKiosk(k, 25.0, 90.5, 60.0);
    EXPECT_EQ(k.state(), KioskState::ReturningHome);
    EXPECT_EQ(r.homeEvents, 1);
    EXPECT_NEAR(r.rotation, 10.0f * 65.0f, 1e-2f); // turned until 90 s exactly, not during the return

    r = runKiosk(k, 90.5, 92.4, 60.0);
    EXPECT_EQ(r.rotation, 0.0f);
    r = runKiosk(k, 92.4, 102.5, 60.0);
    EXPECT_EQ(k.state(), KioskState::Turntable);
    EXPECT_NEAR(r.rotation, 10.0f * (10.0f - 1.0f), 1e-2f); // resumed at 92.5 s with a fresh ramp
    r = runKiosk(k, 102.5, 400.0, 30.0);
    EXPECT_EQ(r.homeEvents, 0); // home once per idle spell, not every 90 s
    EXPECT_EQ(k.state(), KioskState::Turntable);
}

TEST(ViewerKiosk, anyInputStopsTheTurntableAtOnceAndRestartsTheIdleClock) {
    Kiosk k;
    runKiosk(k, 0.0, 30.0, 60.0);
    ASSERT_EQ(k.state(), KioskState::Turntable);
    k.noteInput(30.01);
    EXPECT_EQ(k.state(), KioskState::Interactive);
    KioskRun r = runKiosk(k, 30.0, 50.0, 60.0);
    EXPECT_EQ(r.rotation, 0.0f);
    EXPECT_EQ(k.state(), KioskState::Interactive);
    r = runKiosk(k, 50.0, 52.01, 60.0);
    EXPECT_EQ(k.state(), KioskState::Turntable);
    EXPECT_GT(r.rotation, 0.0f);
    EXPECT_NEAR(k.idleSeconds(52.01), 22.0, 1e-6);

    // Input during the return home cancels it too; the next return comes a full 90 s later.
    runKiosk(k, 52.01, 121.0, 60.0);
    ASSERT_EQ(k.state(), KioskState::ReturningHome);
    k.noteInput(121.0);
    EXPECT_EQ(k.state(), KioskState::Interactive);
    r = runKiosk(k, 121.0, 210.0, 60.0);
    EXPECT_EQ(r.homeEvents, 0);
    r = runKiosk(k, 210.0, 212.0, 60.0);
    EXPECT_EQ(r.homeEvents, 1);
}

TEST(ViewerKiosk, turntableIsFrameRateIndependentAndIgnoresBadTimes) {
    Kiosk a, b, c;
    const KioskRun ra = runKiosk(a, 0.0, 150.0, 60.0);
    const KioskRun rb = runKiosk(b, 0.0, 150.0, 144.0);
    const KioskRun rc = runKiosk(c, 0.0, 150.0, 0.5); // one update every 2 s still sees the home event
    EXPECT_NEAR(rb.rotation, ra.rotation, 0.01f * ra.rotation);
    EXPECT_NEAR(rc.rotation, ra.rotation, 0.01f * ra.rotation);
    EXPECT_EQ(ra.homeEvents, 1);
    EXPECT_EQ(rc.homeEvents, 1);
    const float before = ra.rotation;
    EXPECT_EQ(a.update(std::nan("")).azimuthDeltaDeg, 0.0f);
    EXPECT_EQ(a.update(100.0).azimuthDeltaDeg, 0.0f); // backwards: no time passes
    EXPECT_NEAR(a.update(151.0).azimuthDeltaDeg, 10.0f, 1e-3f);
    EXPECT_GT(before, 0.0f);
}

TEST(ViewerKiosk, visitorsCannotQuitButGesturesAndTheOperatorChordWork) {
    EXPECT_FALSE(kioskPermits(ViewerAction::Quit));
    EXPECT_FALSE(kioskPermits(ViewerAction::LeaveFullscreen));
    EXPECT_FALSE(kioskPermits(ViewerAction::ShowPanel));
    EXPECT_TRUE(kioskPermits(ViewerAction::Gesture));
    EXPECT_TRUE(kioskPermits(ViewerAction::ResetView));
    EXPECT_TRUE(kioskPermits(ViewerAction::OperatorQuit));
}

TEST(ViewerKiosk, drivesTheControllerRoundAndBackHome) {
    asset::Bounds b;
    b.extend({-50, 0, -50});
    b.extend({50, 120, 50});
    auto made = OrbitController::create(b);
    ASSERT_TRUE(made.ok());
    OrbitController ctl = std::move(made).value();
    ctl.orbit(60.0f, 20.0f); // a visitor left it here
    ctl.zoomAt(1.5f, {900, 300});
    Kiosk k;
    float turned = 0.0f;
    for (int i = 1; i <= 60 * 95; ++i) {
        const KioskOutput o = k.update(i / 60.0);
        if (o.returnHome) ctl.resetToHome();
        if (o.azimuthDeltaDeg != 0.0f) ctl.orbit(o.azimuthDeltaDeg, 0.0f);
        turned += o.azimuthDeltaDeg;
        ctl.update(1.0 / 60.0);
    }
    EXPECT_GT(turned, 600.0f);
    // At 95 s it has been home (at 90 s) and turned for 2.5 s since 92.5 s: 2 s of ramp (10 deg) and
    // 0.5 s at 10 deg/s, 15 deg from the home azimuth.
    EXPECT_NEAR(ctl.azimuthDeg(), 15.0f, 0.05f);
    EXPECT_NEAR(ctl.elevationDeg(), 15.0f, 1e-3f);
    EXPECT_NEAR(ctl.distanceMm(), ctl.homeDistanceMm(), 1e-3f * ctl.homeDistanceMm());
    EXPECT_LT(glm::length(ctl.targetMm() - b.center()), 1e-2f);
}
