#pragma once
// Gesture recogniser for the visitor viewer: touch points, mouse events and their timestamps in,
// camera deltas out. Pure (no window system, no Vulkan), so that tests can drive it with synthetic
// touch sequences. The conventions are those visitors know from <model-viewer> and Sketchfab:
//   one finger        orbit (turntable: azimuth and elevation, never roll)
//   two fingers       pan with the centroid; pinch zooms about the pinch centre; a twist rotates the
//                     light (or is ignored, or is reported as roll; see TwistMode)
//   double tap        frame the point under the finger
//   three-finger tap  reset to the home view
//   mouse             left drag orbits, right or middle drag pans, the wheel zooms about the cursor,
//                     a left double click frames the point under the cursor
//
// Coordinates are framebuffer pixels, origin at the top left, y down (what GLFW and XInput2 report,
// after scaling window coordinates by the content scale). Times are seconds on any monotonic clock.
// Distances in Settings are in logical pixels (1/96 inch on a standard screen) and are multiplied by
// Settings::contentScale, so that a 10 px tap slop is the same physical size on a 4K table.
//
// Bad input (NaN or infinite coordinates or times, an Up for an id that is not down, a Down for an
// id already down) is ignored; it never produces a NaN delta.
#include <glm/glm.hpp>

#include <deque>
#include <map>
#include <optional>

namespace vitrine::render {

// What a two-finger twist does.
enum class TwistMode {
    Off,   // nothing
    Light, // GestureOutput::lightRotationDeg: the light turns about the vertical axis (default)
    Roll,  // GestureOutput::rollDeg: for a caller that wants a free (non-turntable) camera
};

struct GestureSettings {
    // A touch (or click) that ends within tapMaxSeconds of its start and whose fingers never moved
    // more than tapSlopPx from where they came down is a tap, not a drag. Motion within the slop is
    // not applied, so that tapping does not jiggle the view; once a finger leaves the slop the
    // whole motion from the touch-down point is applied (nothing is lost).
    double tapMaxSeconds = 0.25;   // s (Android's ViewConfiguration uses 0.1-0.3 s)
    float tapSlopPx = 10.0f;        // logical px (Android's touch slop is 8 dp)
    // The second tap of a double tap must start within doubleTapSeconds of the end of the first and
    // land within doubleTapRadiusPx of it.
    double doubleTapSeconds = 0.30; // s (Android: 0.3 s)
    float doubleTapRadiusPx = 40.0f; // logical px
    // Orbit speed: degrees per logical pixel of finger or cursor travel. 0.3 turns a drag across a
    // 1200 px wide screen into one full turn.
    float orbitDegPerPx = 0.3f;
    // Zoom factor per wheel notch (GLFW reports 1.0 per notch; trackpads report fractions).
    float wheelZoomPerNotch = 1.15f;
    // Below this finger separation (logical px) a pinch ratio and twist angle are too noisy to use;
    // the two fingers then only pan.
    float minPinchSpanPx = 30.0f;
    // Fling: the release velocity is the motion of the last flingWindowSeconds before the release.
    // A finger that rested for longer than that before lifting releases no fling.
    double flingWindowSeconds = 0.08; // s
    TwistMode twist = TwistMode::Light;
    // Framebuffer pixels per logical pixel (glfwGetWindowContentScale); values <= 0 or non-finite
    // are treated as 1.
    float contentScale = 1.0f;
};

enum class TouchPhase { Down, Move, Up, Cancel };

struct TouchEvent {
    int id = 0;            // stable for the life of one touch (XInput2 touch id)
    TouchPhase phase = TouchPhase::Down;
    glm::vec2 px{0.0f};    // framebuffer pixels
    double time = 0.0;     // s
};

enum class MouseButton { Left, Right, Middle };

// The velocity of the motion at the moment the fingers (or the button) let go, for inertia.
struct Fling {
    float azimuthDegPerS = 0.0f;
    float elevationDegPerS = 0.0f;
    glm::vec2 panPxPerS{0.0f};
};

// What happened since the last take(). Deltas add up: a caller that polls once per frame gets the
// sum of every event of that frame.
struct GestureOutput {
    // Orbit: as if the visitor had grabbed the object's front surface. Dragging right turns the
    // object right (the camera's azimuth decreases); dragging down shows more of the top (the
    // camera's elevation increases).
    float azimuthDeg = 0.0f;
    float elevationDeg = 0.0f;
    // Pan: the screen distance the content should follow the fingers, framebuffer px, y down.
    glm::vec2 panPx{0.0f};
    // Zoom: the factor the content should grow by (>1 closer), about zoomCentrePx. Apply the pan
    // first, then the zoom: for a two-finger gesture the composition is exactly the similarity
    // transform that carries the fingers' old positions to their new ones.
    float zoom = 1.0f;
    glm::vec2 zoomCentrePx{0.0f};
    // Twist (TwistMode::Light): degrees, positive counter-clockwise as the visitor sees the screen.
    float lightRotationDeg = 0.0f;
    float rollDeg = 0.0f; // TwistMode::Roll, same sign convention
    std::optional<glm::vec2> frameAtPx; // a double tap (or double click) here
    bool reset = false;                 // a three-finger tap
    bool grabbed = false;               // a finger or button went down: stop any inertia or animation
    std::optional<Fling> fling;         // the gesture ended while moving
    bool anyInput = false;              // any event at all (for kiosk idle timing)

    bool hasMotion() const;             // a non-zero orbit, pan, zoom or twist
};

class GestureRecognizer {
public:
    explicit GestureRecognizer(const GestureSettings& settings = {});

    void touch(const TouchEvent& event);
    void mouseButton(MouseButton button, bool pressed, glm::vec2 px, double time);
    void mouseMove(glm::vec2 px, double time);
    // notches > 0: the wheel turned away from the user (zoom in), as GLFW's y offset.
    void wheel(float notches, glm::vec2 px, double time);

    // Everything since the previous take(); clears it.
    GestureOutput take();

    bool active() const;          // a finger or a mouse button is down
    int touchCount() const { return int(m_touches.size()); }
    const GestureSettings& settings() const { return m_settings; }

private:
    struct Touch {
        glm::vec2 down{0.0f};    // where it came down
        glm::vec2 applied{0.0f}; // the position up to which its motion has been turned into deltas
        glm::vec2 now{0.0f};
        double lastTime = 0.0;   // of its previous event: the time span its next move covers
    };
    struct Sample { // one emitted delta, for the fling estimate
        double t0, t1;
        float az, el;
        glm::vec2 pan;
    };

    float scaled(float logicalPx) const { return logicalPx * m_scale; }
    void applyTouchMotion(double t0, double time);
    void pushSample(const Sample& s);
    void emitOrbit(glm::vec2 deltaPx, double t0, double t1);
    void emitPan(glm::vec2 deltaPx, double t0, double t1);
    void endMotion(double time); // computes the fling of the motion that just ended
    void registerTap(glm::vec2 px, double downTime, double upTime);

    GestureSettings m_settings;
    float m_scale = 1.0f;
    GestureOutput m_out;

    std::map<int, Touch> m_touches;
    // The current touch sequence: from the first finger down to the last finger up.
    double m_seqStart = 0.0;
    int m_seqMaxFingers = 0;
    bool m_seqEngaged = false; // some finger left the slop: this is a drag, not a tap

    // Mouse.
    std::optional<MouseButton> m_button;
    glm::vec2 m_cursor{0.0f};
    bool m_cursorKnown = false;
    glm::vec2 m_pressAt{0.0f};
    double m_pressTime = 0.0;
    double m_lastMouseTime = 0.0;
    bool m_mouseMoved = false;

    // The last single tap (or click), for double-tap detection.
    std::optional<glm::vec2> m_lastTapAt;
    double m_lastTapEnd = 0.0;

    std::deque<Sample> m_samples;
};

} // namespace vitrine::render
