#pragma once
// Kiosk mode for unattended screens: a state machine driven by time and "input happened", producing
// the turntable's azimuth increments and the moment to return home. Pure: the viewer feeds it the
// clock and GestureOutput::anyInput, and forwards its output to the OrbitController
// (orbit(azimuthDeltaDeg, 0) and resetToHome()).
//
// Timeline after the last input (defaults):
//   0 s .. 20 s   Interactive: nothing moves by itself
//   20 s          Turntable: the object turns at turntableDegPerS, easing in over turntableRampS
//   90 s          ReturningHome: returnHome fires once, the turntable pauses for returnSeconds (2.5 s) while
//                 the controller eases home, then the Turntable resumes from the home view and runs
//                 until the next input
// Any input returns to Interactive at once (the turntable stops in the same frame).
//
// Bad input: non-finite times are ignored; time going backwards is treated as no time passing.
namespace vitrine::render {

struct KioskSettings {
    double idleBeforeTurntableS = 20.0; // s without input before the turntable starts
    double idleBeforeHomeS = 90.0;      // s without input before the view returns home (> the above)
    float turntableDegPerS = 10.0f;     // degrees of azimuth per second (36 s a turn); sign sets the sense
    double turntableRampS = 2.0;        // s to reach full speed (linear), so the start is not a jolt
    double returnSeconds = 2.5;         // s the turntable waits while the controller eases home (the
                                        // controller's animation ends after 11.5 ease time constants,
                                        // 2.3 s at its default 0.2 s)
};

enum class KioskState { Interactive, Turntable, ReturningHome };

struct KioskOutput {
    KioskState state = KioskState::Interactive;
    float azimuthDeltaDeg = 0.0f; // turntable rotation since the previous update
    bool returnHome = false;      // true once, on entering ReturningHome
};

// Actions a viewer can take on input. In kiosk mode the visitor must not be able to leave the
// viewer: kioskPermits() is false for Quit (Escape, Q, the window's close button, any touch or
// gesture bound to quitting), LeaveFullscreen (F11, a double tap on a title bar) and ShowPanel (the
// operator panel). Gestures themselves (orbit, pan, zoom, twist, frame, reset) stay allowed.
// OperatorQuit (a keyboard-only chord such as Ctrl+Alt+Q, which no touch can produce) stays
// allowed, so that staff with a keyboard can still close the viewer.
enum class ViewerAction { Gesture, ResetView, Quit, LeaveFullscreen, ShowPanel, OperatorQuit };
bool kioskPermits(ViewerAction action);

class Kiosk {
public:
    explicit Kiosk(const KioskSettings& settings = {}, double startTime = 0.0);

    void noteInput(double time);           // any touch, click, key or wheel
    KioskOutput update(double time);       // call once per frame with the frame's time

    KioskState state() const { return m_state; }
    double idleSeconds(double time) const; // since the last input
    const KioskSettings& settings() const { return m_settings; }

private:
    KioskSettings m_settings;
    KioskState m_state = KioskState::Interactive;
    double m_lastInput = 0.0;
    double m_lastUpdate = 0.0;
    double m_turntableSince = 0.0; // when the turntable (re)started, for the ramp
    double m_returnSince = 0.0;
    bool m_returnedHome = false;   // returnHome has fired since the last input
};

} // namespace vitrine::render
