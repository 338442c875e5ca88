#pragma once
// Orbit camera controller for the viewer: consumes GestureOutput deltas, adds inertia and limits,
// animates framing and the return home, and produces the CameraSpec that `vitrine render` draws, so
// that the viewer and the headless path show the same image for the same state.
//
// State: azimuth and elevation (degrees, the CameraSpec conventions: azimuth 0 looks from +Z towards
// -Z, positive moves the camera towards +X; positive elevation looks down from above), distance from
// the target (mm) and the target point (mm, world space). The eye is
//   target + distance * (sin az cos el, sin el, cos az cos el).
// Pure: no window system, no Vulkan. Pixels are framebuffer pixels, origin top left, y down.
#include "vitrine/asset.h"
#include "vitrine/renderer/gestures.h"
#include "vitrine/renderer/render_settings.h"
#include "vitrine/result.h"

#include <glm/glm.hpp>

#include <optional>

namespace vitrine::render {

struct OrbitSettings {
    float yfovDeg = 35.0f;            // vertical field of view, as CameraSpec::yfovDeg
    float homeAzimuthDeg = 0.0f;      // the home view: CameraSpec's default orbit
    float homeElevationDeg = 15.0f;
    float minElevationDeg = -85.0f;   // short of the poles, where a turntable's azimuth degenerates
    float maxElevationDeg = 85.0f;
    // Inertia: after a fling the velocity decays as exp(-t / inertiaTimeConstantS). The motion is
    // integrated exactly over each dt (v0 tau (1 - exp(-dt / tau))), so the path does not depend on
    // the frame rate. The velocity falls under 1 % after tau ln 100 = 4.6 tau (1.15 s at 0.25 s).
    float inertiaTimeConstantS = 0.25f;
    // Framing (double tap) and the return home approach their goal exponentially with this time
    // constant (to within 1 % after 4.6 tau), also exactly integrated; the animation ends, landing
    // exactly on its goal, once the offset is negligible or at the latest after 11.5 tau (1e-5 left).
    float easeTimeConstantS = 0.2f;
    // Near limit: the bounds centre stays at least this many bounding radii in front of the eye
    // (measured along the view direction), so every surface is at least (factor - 1) * radius in
    // front of the eye and no near plane closer than that cuts the object.
    float minDistanceFactor = 1.1f;
    // Far limit: at most this many times the home distance (where the bounding sphere just fills the
    // narrower field of view), so the object never shrinks below about 1/maxDistanceFactor of the view.
    float maxDistanceFactor = 4.0f;
    // Pan limit: the target stays inside the bounding box grown on every side by this fraction of its
    // diagonal and inside the bounding sphere, so some of the object is always near the middle of the
    // screen and camera.cpp's depth range (distance +- 2 radii about the target) holds all of it.
    float panMarginFraction = 0.1f;
    // A double tap centres the point and multiplies the distance by this factor (closer).
    float frameZoom = 0.5f;
};

class OrbitController {
public:
    // Errors: empty or non-finite bounds, a field of view outside (0, 180) degrees, elevation limits
    // outside [-89.9, 89.9] or inverted, non-positive time constants or distance factors.
    static Result<OrbitController> create(const asset::Bounds& boundsMm, const OrbitSettings& settings = {});

    // The framebuffer size; zero or negative (a minimised window) keeps the previous size.
    void setViewport(int widthPx, int heightPx);

    // Applies one frame's gestures: deltas at once (direct manipulation stops inertia and animation),
    // a fling starts inertia, reset starts the return home. frameAtPx is not handled here: the caller
    // picks the world point under it (depth buffer) and calls framePoint(); without a hit it may use
    // pointOnTargetPlane().
    void apply(const GestureOutput& gestures);

    // Advances inertia and animation by dt seconds (ignored when not finite or not positive).
    void update(double dtSeconds);

    // Direct manipulation (each clamps to the limits at once).
    void orbit(float dAzimuthDeg, float dElevationDeg);
    void pan(glm::vec2 deltaPx);                    // the content follows by deltaPx
    void zoomAt(float factor, glm::vec2 centrePx);  // factor > 1 closer; the point under centrePx at
                                                    // the target's depth stays under it
    // Animated moves.
    void framePoint(const glm::vec3& pointMm);
    void resetToHome(bool animate = true);
    void stop();                                    // no inertia, no animation

    CameraSpec cameraSpec() const;                  // Kind::Orbit, with targetMm set

    float azimuthDeg() const { return m_az; }       // wrapped into (-180, 180]
    float elevationDeg() const { return m_el; }
    float distanceMm() const { return m_dist; }
    const glm::vec3& targetMm() const { return m_target; }
    glm::vec3 eyeMm() const;
    bool moving() const;                            // inertia or an animation is running
    bool animating() const { return m_goal.has_value(); }
    const Fling& velocity() const { return m_vel; }
    float homeDistanceMm() const { return m_homeDist; }
    float minDistanceMm() const;                    // for the current target and direction
    float maxDistanceMm() const { return m_homeDist * m_settings.maxDistanceFactor; }
    float boundingRadiusMm() const { return m_radius; }
    const glm::vec3& boundsCentreMm() const { return m_centre; }

    // Pinhole projection of a world point (mm) to framebuffer pixels with the current state; the
    // same camera camera.cpp builds from cameraSpec(). Points behind the eye return nullopt.
    std::optional<glm::vec2> project(const glm::vec3& pointMm) const;
    // The world point (mm) under a pixel on the plane through the target facing the camera.
    glm::vec3 pointOnTargetPlane(glm::vec2 px) const;
    // The viewing ray through a pixel (origin: the eye, mm; direction: unit), for a caller that picks
    // the surface under a double tap on the CPU instead of reading the depth buffer.
    struct Ray {
        glm::vec3 originMm;
        glm::vec3 direction;
    };
    Ray rayThrough(glm::vec2 px) const;

private:
    struct Pose {
        float az, el, dist;
        glm::vec3 target;
    };
    OrbitController() = default;
    void clampPose();
    float mmPerPx() const; // at the target's depth
    void basis(glm::vec3& dir, glm::vec3& right, glm::vec3& up) const;

    OrbitSettings m_settings;
    glm::vec3 m_centre{0.0f};
    glm::vec3 m_boxMin{0.0f}, m_boxMax{0.0f}; // the pan box (grown)
    float m_radius = 1.0f;
    float m_homeDist = 1.0f;
    int m_width = 1280, m_height = 960;

    float m_az = 0.0f, m_el = 0.0f, m_dist = 1.0f;
    glm::vec3 m_target{0.0f};
    Fling m_vel;
    std::optional<Pose> m_goal;
    double m_goalElapsed = 0.0; // s since the animation started
};

} // namespace vitrine::render
