#include "vitrine/renderer/gestures.h"

#include <algorithm>
#include <cmath>

namespace vitrine::render {
namespace {

constexpr float kPi = 3.14159265358979f;

bool finite(glm::vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// Angle difference wrapped into (-pi, pi], so that a twist across the +-180 degree seam is small.
float wrapPi(float a) {
    while (a > kPi) a -= 2.0f * kPi;
    while (a <= -kPi) a += 2.0f * kPi;
    return a;
}

} // namespace

bool GestureOutput::hasMotion() const {
    return azimuthDeg != 0.0f || elevationDeg != 0.0f || panPx != glm::vec2(0.0f) || zoom != 1.0f ||
           lightRotationDeg != 0.0f || rollDeg != 0.0f;
}

GestureRecognizer::GestureRecognizer(const GestureSettings& settings) : m_settings(settings) {
    m_scale = (std::isfinite(settings.contentScale) && settings.contentScale > 0.0f) ? settings.contentScale : 1.0f;
}

bool GestureRecognizer::active() const { return !m_touches.empty() || m_button.has_value(); }

// The screen-space motion is kept as one similarity without rotation, p -> S p + T, composed event by
// event, so that however many pinch and pan events fall into one frame, take() hands out exactly their
// composition (see GestureOutput::zoom). While events arrive m_out.zoom holds S, m_out.panPx holds T and
// m_out.zoomCentrePx the last zoom centre; take() rewrites them as "pan, then zoom about the centre".

void GestureRecognizer::pushSample(const Sample& s) {
    // Only the last flingWindowSeconds matter: a long drag keeps a bounded history.
    while (!m_samples.empty() && m_samples.front().t1 < s.t1 - 2.0 * m_settings.flingWindowSeconds) m_samples.pop_front();
    m_samples.push_back(s);
}

void GestureRecognizer::emitOrbit(glm::vec2 d, double t0, double t1) {
    const float k = m_settings.orbitDegPerPx / m_scale;
    const float az = -d.x * k, el = d.y * k;
    m_out.azimuthDeg += az;
    m_out.elevationDeg += el;
    pushSample({t0, t1, az, el, glm::vec2(0.0f)});
}

void GestureRecognizer::emitPan(glm::vec2 d, double t0, double t1) {
    m_out.panPx += d; // p -> S p + T + d
    pushSample({t0, t1, 0.0f, 0.0f, d});
}

void GestureRecognizer::applyTouchMotion(double t0, double time) {
    if (!m_seqEngaged) {
        const float slop = scaled(m_settings.tapSlopPx);
        for (const auto& [id, t] : m_touches)
            if (glm::length(t.now - t.down) > slop) m_seqEngaged = true;
        if (!m_seqEngaged) return;
    }
    const int n = int(m_touches.size());
    if (n == 1 && m_seqMaxFingers == 1) {
        Touch& t = m_touches.begin()->second;
        emitOrbit(t.now - t.applied, t0, time);
    } else if (n == 2 && m_seqMaxFingers == 2) {
        const Touch& ta = m_touches.begin()->second;
        const Touch& tb = std::next(m_touches.begin())->second;
        const glm::vec2 a = ta.applied, b = tb.applied, a1 = ta.now, b1 = tb.now;
        const glm::vec2 c = 0.5f * (a + b), c1 = 0.5f * (a1 + b1);
        const float span = glm::length(b - a), span1 = glm::length(b1 - a1);
        const float minSpan = scaled(m_settings.minPinchSpanPx);
        if (span >= minSpan && span1 >= minSpan) {
            // The similarity carrying (a, b) to (a1, b1) maps c to c1 and scales by span1/span:
            // p -> c1 + s (p - c). Compose it onto the accumulated map.
            const float s = span1 / span;
            m_out.zoom *= s;
            m_out.panPx = s * m_out.panPx + c1 - s * c;
            m_out.zoomCentrePx = c1;
            pushSample({t0, time, 0.0f, 0.0f, c1 - c});
            const glm::vec2 e = b - a, e1 = b1 - a1;
            // Screen y points down, so a screen-space angle increase is clockwise for the visitor.
            const float twistDeg = -wrapPi(std::atan2(e1.y, e1.x) - std::atan2(e.y, e.x)) * 180.0f / kPi;
            if (m_settings.twist == TwistMode::Light) m_out.lightRotationDeg += twistDeg;
            if (m_settings.twist == TwistMode::Roll) m_out.rollDeg += twistDeg;
        } else {
            emitPan(c1 - c, t0, time);
        }
    }
    // Three or more fingers: no continuous gesture (only the three-finger tap).
    for (auto& [id, t] : m_touches) t.applied = t.now;
}

void GestureRecognizer::endMotion(double time) {
    // Velocity over the last flingWindowSeconds, prorating a sample that straddles the window start.
    const double w = m_settings.flingWindowSeconds;
    const double from = time - w;
    double earliest = time;
    float az = 0.0f, el = 0.0f;
    glm::vec2 pan{0.0f};
    for (const Sample& s : m_samples) {
        if (s.t1 <= from) continue;
        const double start = std::max(s.t0, from);
        const double len = s.t1 - s.t0;
        const float frac = len > 1e-9 ? float((s.t1 - start) / len) : 1.0f;
        az += frac * s.az, el += frac * s.el, pan += frac * s.pan;
        earliest = std::min(earliest, start);
    }
    m_samples.clear();
    const double duration = time - earliest;
    if (duration < 1e-4) return; // nothing moved within the window: the finger rested, no fling
    const float inv = float(1.0 / duration);
    Fling f{az * inv, el * inv, pan * inv};
    if (f.azimuthDegPerS == 0.0f && f.elevationDegPerS == 0.0f && f.panPxPerS == glm::vec2(0.0f)) return;
    m_out.fling = f;
}

void GestureRecognizer::registerTap(glm::vec2 px, double downTime, double upTime) {
    if (m_lastTapAt && downTime - m_lastTapEnd <= m_settings.doubleTapSeconds &&
        glm::length(px - *m_lastTapAt) <= scaled(m_settings.doubleTapRadiusPx)) {
        m_out.frameAtPx = px;
        m_lastTapAt.reset();
        return;
    }
    m_lastTapAt = px;
    m_lastTapEnd = upTime;
}

void GestureRecognizer::touch(const TouchEvent& e) {
    if (!finite(e.px) || !std::isfinite(e.time)) return;
    auto it = m_touches.find(e.id);
    switch (e.phase) {
    case TouchPhase::Down: {
        if (it != m_touches.end()) return;
        if (m_touches.empty()) {
            m_seqStart = e.time;
            m_seqMaxFingers = 0;
            m_seqEngaged = false;
        }
        m_samples.clear(); // a finger added mid-gesture changes the gesture: no fling across it
        m_touches[e.id] = Touch{e.px, e.px, e.px, e.time};
        m_seqMaxFingers = std::max(m_seqMaxFingers, int(m_touches.size()));
        m_out.grabbed = true;
        break;
    }
    case TouchPhase::Move:
        if (it == m_touches.end()) return;
        it->second.now = e.px;
        applyTouchMotion(it->second.lastTime, e.time);
        it->second.lastTime = e.time;
        break;
    case TouchPhase::Up: {
        if (it == m_touches.end()) return;
        it->second.now = e.px;
        applyTouchMotion(it->second.lastTime, e.time);
        const int n = int(m_touches.size());
        // The continuous gesture (orbit with one finger, pan/pinch with two) ends with its first lift;
        // the fingers left behind do nothing until all are up.
        if (m_seqEngaged && n == m_seqMaxFingers && n <= 2) endMotion(e.time);
        const glm::vec2 downAt = it->second.down;
        m_touches.erase(it);
        if (m_touches.empty() && !m_seqEngaged && e.time - m_seqStart <= m_settings.tapMaxSeconds) {
            if (m_seqMaxFingers == 1) registerTap(downAt, m_seqStart, e.time);
            if (m_seqMaxFingers == 3) m_out.reset = true;
        }
        break;
    }
    case TouchPhase::Cancel: // the system took the touch away: no tap, no fling
        if (it == m_touches.end()) return;
        m_touches.erase(it);
        m_samples.clear();
        m_seqEngaged = true; // what is left of the sequence can no longer be a tap
        break;
    }
    m_out.anyInput = true;
}

void GestureRecognizer::mouseButton(MouseButton button, bool pressed, glm::vec2 px, double time) {
    if (!finite(px) || !std::isfinite(time)) return;
    m_out.anyInput = true;
    if (pressed) {
        if (m_button) return; // a second button during a drag is ignored
        m_button = button;
        m_pressAt = m_cursor = px;
        m_cursorKnown = true;
        m_pressTime = m_lastMouseTime = time;
        m_mouseMoved = false;
        m_samples.clear();
        m_out.grabbed = true;
        return;
    }
    if (m_button != button) return;
    mouseMove(px, time);
    if (m_mouseMoved) endMotion(time);
    else if (button == MouseButton::Left && time - m_pressTime <= m_settings.tapMaxSeconds)
        registerTap(m_pressAt, m_pressTime, time);
    m_button.reset();
}

void GestureRecognizer::mouseMove(glm::vec2 px, double time) {
    if (!finite(px) || !std::isfinite(time)) return;
    m_out.anyInput = true;
    // The mouse is precise: a drag applies from the first pixel (no slop); the slop only decides
    // whether the press still counts as a click.
    if (m_button && m_cursorKnown) {
        const glm::vec2 d = px - m_cursor;
        if (*m_button == MouseButton::Left) emitOrbit(d, m_lastMouseTime, time);
        else emitPan(d, m_lastMouseTime, time);
        if (glm::length(px - m_pressAt) > scaled(m_settings.tapSlopPx)) m_mouseMoved = true;
    }
    m_cursor = px;
    m_cursorKnown = true;
    m_lastMouseTime = time;
}

void GestureRecognizer::wheel(float notches, glm::vec2 px, double time) {
    if (!finite(px) || !std::isfinite(time) || !std::isfinite(notches)) return;
    m_out.anyInput = true;
    notches = std::clamp(notches, -10.0f, 10.0f); // a runaway trackpad event cannot zoom by 1e30
    const float z = std::pow(m_settings.wheelZoomPerNotch, notches);
    // p -> px + z (p - px), composed onto the accumulated map.
    m_out.zoom *= z;
    m_out.panPx = z * (m_out.panPx - px) + px;
    m_out.zoomCentrePx = px;
    m_cursor = px;
    m_cursorKnown = true;
}

GestureOutput GestureRecognizer::take() {
    GestureOutput out = m_out;
    m_out = GestureOutput{};
    // Rewrite the accumulated map p -> S p + T as "pan by P, then zoom by S about C", with C the last
    // zoom centre: C + S (p + P - C) = S p + S P + (1 - S) C, so P = (T - (1 - S) C) / S.
    const float s = out.zoom;
    if (s != 1.0f) out.panPx = (out.panPx - (1.0f - s) * out.zoomCentrePx) / s;
    return out;
}

} // namespace vitrine::render
