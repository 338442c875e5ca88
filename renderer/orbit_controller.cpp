#include "vitrine/renderer/orbit_controller.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace vitrine::render {
namespace {

constexpr float kDegToRad = 3.14159265358979f / 180.0f;

float wrap180(float a) {
    a = std::fmod(a, 360.0f);
    if (a > 180.0f) a -= 360.0f;
    if (a <= -180.0f) a += 360.0f;
    return a;
}

bool finite(glm::vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }
bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

} // namespace

Result<OrbitController> OrbitController::create(const asset::Bounds& b, const OrbitSettings& s) {
    if (b.empty() || !finite(b.min) || !finite(b.max)) return makeError("orbit controller: the scene has no finite bounds to orbit");
    if (!(s.yfovDeg > 0.0f && s.yfovDeg < 180.0f))
        return makeError("orbit controller: field of view " + std::to_string(s.yfovDeg) + " deg is outside (0, 180)");
    if (!(s.minElevationDeg >= -89.9f && s.maxElevationDeg <= 89.9f && s.minElevationDeg <= s.maxElevationDeg))
        return makeError("orbit controller: elevation limits must lie in [-89.9, 89.9] deg, lowest first");
    if (!(s.inertiaTimeConstantS > 0.0f && s.easeTimeConstantS > 0.0f && std::isfinite(s.inertiaTimeConstantS) &&
          std::isfinite(s.easeTimeConstantS)))
        return makeError("orbit controller: time constants must be positive seconds");
    if (!(s.minDistanceFactor >= 1.0f && s.maxDistanceFactor >= 1.0f && std::isfinite(s.minDistanceFactor) &&
          std::isfinite(s.maxDistanceFactor) && s.panMarginFraction >= 0.0f && std::isfinite(s.panMarginFraction) &&
          s.frameZoom > 0.0f && s.frameZoom <= 1.0f))
        return makeError("orbit controller: distance factors must be >= 1, the pan margin >= 0 and the frame zoom in (0, 1]");
    OrbitController c;
    c.m_settings = s;
    c.m_centre = b.center();
    c.m_radius = std::max(0.5f * b.diagonal(), 1e-3f); // the same sphere camera.cpp frames
    const glm::vec3 grow(s.panMarginFraction * 2.0f * c.m_radius);
    c.m_boxMin = b.min - grow;
    c.m_boxMax = b.max + grow;
    c.setViewport(c.m_width, c.m_height);
    c.resetToHome(false);
    return c;
}

void OrbitController::setViewport(int widthPx, int heightPx) {
    if (widthPx <= 0 || heightPx <= 0) return;
    m_width = widthPx, m_height = heightPx;
    // camera.cpp's automatic framing: the bounding sphere fits the narrower field of view with 5 %
    // margin. Home is that view, so the viewer's first frame equals `vitrine render`'s default.
    const float aspect = float(m_width) / float(m_height);
    const float yfov = m_settings.yfovDeg * kDegToRad;
    const float xfov = 2.0f * std::atan(std::tan(0.5f * yfov) * aspect);
    m_homeDist = 1.05f * m_radius / std::sin(0.5f * std::min(yfov, xfov));
    clampPose();
}

void OrbitController::basis(glm::vec3& dir, glm::vec3& right, glm::vec3& up) const {
    const float az = m_az * kDegToRad, el = m_el * kDegToRad;
    dir = glm::vec3(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
    right = glm::vec3(std::cos(az), 0.0f, -std::sin(az)); // normalize(cross(-dir, +Y)), as glm::lookAt
    up = glm::cross(right, -dir);
}

glm::vec3 OrbitController::eyeMm() const {
    glm::vec3 dir, right, up;
    basis(dir, right, up);
    return m_target + dir * m_dist;
}

float OrbitController::mmPerPx() const {
    return 2.0f * m_dist * std::tan(0.5f * m_settings.yfovDeg * kDegToRad) / float(m_height);
}

float OrbitController::minDistanceMm() const {
    // The bounds centre must lie at least R = minDistanceFactor radii in front of the eye along the
    // view direction: depth(centre) = dist + dot(target - centre, dir) >= R. Every point of the
    // bounding sphere then has a depth of at least (factor - 1) radius, and (with the target inside
    // the sphere, see clampPose) at least dist - 2 radius, camera.cpp's near plane.
    glm::vec3 dir, right, up;
    basis(dir, right, up);
    const float R = m_radius * m_settings.minDistanceFactor;
    return std::max(R - glm::dot(m_target - m_centre, dir), 1e-3f * m_radius);
}

void OrbitController::clampPose() {
    m_az = wrap180(m_az);
    m_el = std::clamp(m_el, m_settings.minElevationDeg, m_settings.maxElevationDeg);
    m_target = glm::clamp(m_target, m_boxMin, m_boxMax);
    // And within the bounding sphere: camera.cpp's depth range is the distance +- 2 radii about the
    // target, which then holds every point of the object (at most |target - centre| + radius away).
    const glm::vec3 o = m_target - m_centre;
    const float len = glm::length(o);
    if (len > m_radius) m_target = m_centre + o * (m_radius / len);
    const float lo = minDistanceMm();
    m_dist = std::clamp(m_dist, lo, std::max(lo, maxDistanceMm()));
}

void OrbitController::orbit(float dAz, float dEl) {
    if (!std::isfinite(dAz) || !std::isfinite(dEl)) return;
    m_az += dAz;
    m_el += dEl;
    clampPose();
}

void OrbitController::pan(glm::vec2 d) {
    if (!finite(d)) return;
    glm::vec3 dir, right, up;
    basis(dir, right, up);
    // The content follows the fingers: the camera (and its target) moves the other way. Screen y is
    // down, so content moving down means the target moves up.
    const float k = mmPerPx();
    m_target += (-d.x * right + d.y * up) * k;
    clampPose();
}

glm::vec3 OrbitController::pointOnTargetPlane(glm::vec2 px) const {
    glm::vec3 dir, right, up;
    basis(dir, right, up);
    const glm::vec2 u = px - 0.5f * glm::vec2(float(m_width), float(m_height));
    const float k = mmPerPx();
    return m_target + right * (u.x * k) - up * (u.y * k);
}

OrbitController::Ray OrbitController::rayThrough(glm::vec2 px) const {
    const glm::vec3 eye = eyeMm();
    return Ray{eye, glm::normalize(pointOnTargetPlane(px) - eye)};
}

void OrbitController::zoomAt(float factor, glm::vec2 centrePx) {
    if (!std::isfinite(factor) || factor <= 0.0f || !finite(centrePx)) return;
    // Dolly towards the target and slide the target towards the point under the cursor by the same
    // fraction: a point x on the target plane stays where it was on screen when the target moves by
    // (x - target)(1 - d1/d) (similar triangles through the eye).
    const glm::vec3 x = pointOnTargetPlane(centrePx);
    const float lo = minDistanceMm();
    const float d1 = std::clamp(m_dist / factor, lo, std::max(lo, maxDistanceMm()));
    m_target += (x - m_target) * (1.0f - d1 / m_dist);
    m_dist = d1;
    clampPose();
}

void OrbitController::framePoint(const glm::vec3& p) {
    if (!finite(p)) return;
    stop();
    const Pose start{m_az, m_el, m_dist, m_target};
    // Evaluate the goal's limits with the goal's target.
    m_target = p;
    m_dist *= m_settings.frameZoom;
    clampPose();
    m_goal = Pose{m_az, m_el, m_dist, m_target};
    m_goalElapsed = 0.0;
    m_az = start.az, m_el = start.el, m_dist = start.dist, m_target = start.target;
}

void OrbitController::resetToHome(bool animate) {
    stop();
    const Pose home{wrap180(m_settings.homeAzimuthDeg), m_settings.homeElevationDeg, m_homeDist, m_centre};
    if (animate) {
        m_goal = home;
        m_goalElapsed = 0.0;
        return;
    }
    m_az = home.az, m_el = home.el, m_dist = home.dist, m_target = home.target;
    clampPose();
}

void OrbitController::stop() {
    m_vel = Fling{};
    m_goal.reset();
}

bool OrbitController::moving() const {
    return m_goal.has_value() || m_vel.azimuthDegPerS != 0.0f || m_vel.elevationDegPerS != 0.0f ||
           m_vel.panPxPerS != glm::vec2(0.0f);
}

void OrbitController::apply(const GestureOutput& g) {
    if (g.grabbed) stop();
    if (g.hasMotion()) {
        stop();
        orbit(g.azimuthDeg, g.elevationDeg);
        pan(g.panPx);
        if (g.zoom != 1.0f) zoomAt(g.zoom, g.zoomCentrePx);
    }
    if (g.fling) {
        const Fling& f = *g.fling;
        if (std::isfinite(f.azimuthDegPerS) && std::isfinite(f.elevationDegPerS) && finite(f.panPxPerS)) m_vel = f;
    }
    if (g.reset) resetToHome(true);
}

void OrbitController::update(double dt) {
    if (!std::isfinite(dt) || dt <= 0.0) return;
    if (m_goal) {
        // Exponential approach, exact for any dt: the remaining offset shrinks by exp(-dt / tau).
        const float k = float(std::exp(-dt / m_settings.easeTimeConstantS));
        const Pose& g = *m_goal;
        m_az = g.az + wrap180(m_az - g.az) * k;
        m_el = g.el + (m_el - g.el) * k;
        m_dist = g.dist + (m_dist - g.dist) * k;
        m_target = g.target + (m_target - g.target) * k;
        m_goalElapsed += dt;
        const bool settled = std::abs(wrap180(m_az - g.az)) < 1e-3f && std::abs(m_el - g.el) < 1e-3f &&
                             std::abs(m_dist - g.dist) < 1e-5f * m_radius && glm::length(m_target - g.target) < 1e-5f * m_radius;
        const bool done = settled || m_goalElapsed > m_settings.easeTimeConstantS * std::log(1e5);
        if (done) m_az = g.az, m_el = g.el, m_dist = g.dist, m_target = g.target, m_goal.reset();
        clampPose();
    }
    if (m_vel.azimuthDegPerS != 0.0f || m_vel.elevationDegPerS != 0.0f || m_vel.panPxPerS != glm::vec2(0.0f)) {
        // v(t) = v0 exp(-t / tau); the displacement over dt is v0 tau (1 - exp(-dt / tau)), exactly,
        // so 60 Hz and 144 Hz integration follow the same path.
        const double tau = m_settings.inertiaTimeConstantS;
        const float k = float(std::exp(-dt / tau));
        const float move = float(tau) * (1.0f - k);
        const float elBefore = m_el;
        orbit(m_vel.azimuthDegPerS * move, m_vel.elevationDegPerS * move);
        pan(m_vel.panPxPerS * move);
        m_vel.azimuthDegPerS *= k;
        m_vel.elevationDegPerS *= k;
        m_vel.panPxPerS *= k;
        // At an elevation limit the vertical spin stops rather than pushing against it.
        if (m_vel.elevationDegPerS != 0.0f && m_el == elBefore) m_vel.elevationDegPerS = 0.0f;
        // Below a thousandth of a degree (or pixel) per second nothing visible moves any more.
        if (std::abs(m_vel.azimuthDegPerS) < 1e-3f) m_vel.azimuthDegPerS = 0.0f;
        if (std::abs(m_vel.elevationDegPerS) < 1e-3f) m_vel.elevationDegPerS = 0.0f;
        if (glm::length(m_vel.panPxPerS) < 1e-3f) m_vel.panPxPerS = glm::vec2(0.0f);
    }
}

CameraSpec OrbitController::cameraSpec() const {
    CameraSpec c;
    c.kind = CameraSpec::Kind::Orbit;
    c.azimuthDeg = m_az;
    c.elevationDeg = m_el;
    c.distanceMm = m_dist;
    c.yfovDeg = m_settings.yfovDeg;
    c.targetMm = m_target;
    return c;
}

std::optional<glm::vec2> OrbitController::project(const glm::vec3& p) const {
    glm::vec3 dir, right, up;
    basis(dir, right, up);
    const glm::vec3 v = p - eyeMm();
    const float z = glm::dot(v, -dir);
    if (!(z > 0.0f)) return std::nullopt;
    const float f = 0.5f * float(m_height) / std::tan(0.5f * m_settings.yfovDeg * kDegToRad);
    return glm::vec2(0.5f * float(m_width) + f * glm::dot(v, right) / z, 0.5f * float(m_height) - f * glm::dot(v, up) / z);
}

} // namespace vitrine::render
