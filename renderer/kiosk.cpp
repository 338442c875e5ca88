#include "vitrine/renderer/kiosk.h"

#include <algorithm>
#include <cmath>

namespace vitrine::render {
namespace {

double sane(double v, double fallback) { return std::isfinite(v) && v >= 0.0 ? v : fallback; }

} // namespace

bool kioskPermits(ViewerAction action) {
    switch (action) {
    case ViewerAction::Gesture:
    case ViewerAction::ResetView:
    case ViewerAction::OperatorQuit: return true;
    case ViewerAction::Quit:
    case ViewerAction::LeaveFullscreen:
    case ViewerAction::ShowPanel: return false;
    }
    return false;
}

Kiosk::Kiosk(const KioskSettings& s, double startTime) : m_settings(s) {
    const KioskSettings d;
    m_settings.idleBeforeTurntableS = sane(s.idleBeforeTurntableS, d.idleBeforeTurntableS);
    m_settings.idleBeforeHomeS = sane(s.idleBeforeHomeS, d.idleBeforeHomeS);
    m_settings.turntableRampS = sane(s.turntableRampS, d.turntableRampS);
    m_settings.returnSeconds = sane(s.returnSeconds, d.returnSeconds);
    if (!std::isfinite(s.turntableDegPerS)) m_settings.turntableDegPerS = d.turntableDegPerS;
    if (!std::isfinite(startTime)) startTime = 0.0;
    m_lastInput = m_lastUpdate = startTime;
}

void Kiosk::noteInput(double time) {
    if (!std::isfinite(time)) return;
    m_lastInput = std::max(time, m_lastInput);
    m_lastUpdate = std::max(m_lastUpdate, m_lastInput);
    m_state = KioskState::Interactive;
    m_returnedHome = false;
}

double Kiosk::idleSeconds(double time) const { return std::max(0.0, time - m_lastInput); }

KioskOutput Kiosk::update(double time) {
    KioskOutput out;
    if (!std::isfinite(time)) {
        out.state = m_state;
        return out;
    }
    const double t = std::max(time, m_lastUpdate);
    // The turntable angle as a function of time since it started: a linear ramp of the speed over
    // rampS, then constant. Differences of this closed form make the rotation independent of the frame
    // rate and of how the frames fall across the state changes.
    auto angle = [&](double since, double at) {
        const double s = std::max(0.0, at - since), ramp = m_settings.turntableRampS, w = m_settings.turntableDegPerS;
        if (ramp <= 0.0) return w * s;
        return s < ramp ? w * s * s / (2.0 * ramp) : w * (s - 0.5 * ramp);
    };
    double t0 = m_lastUpdate;
    double delta = 0.0;
    for (int step = 0; step < 4; ++step) { // at most Interactive -> Turntable -> Returning -> Turntable
        if (m_state == KioskState::Interactive) {
            const double start = m_lastInput + m_settings.idleBeforeTurntableS;
            if (t < start) break;
            m_state = KioskState::Turntable;
            m_turntableSince = start;
            t0 = std::max(t0, start);
        } else if (m_state == KioskState::Turntable) {
            const double home = m_lastInput + m_settings.idleBeforeHomeS;
            const bool goHome = !m_returnedHome && t >= home;
            const double end = goHome ? std::max(home, m_turntableSince) : t;
            const double from = std::max(t0, m_turntableSince);
            if (end > from) delta += angle(m_turntableSince, end) - angle(m_turntableSince, from);
            if (!goHome) break;
            m_state = KioskState::ReturningHome;
            m_returnSince = end;
            m_returnedHome = true;
            out.returnHome = true;
            t0 = end;
        } else {
            const double resume = m_returnSince + m_settings.returnSeconds;
            if (t < resume) break;
            m_state = KioskState::Turntable;
            m_turntableSince = resume;
            t0 = resume;
        }
    }
    m_lastUpdate = t;
    out.state = m_state;
    out.azimuthDeltaDeg = float(delta);
    return out;
}

} // namespace vitrine::render
