// `vitrine view MODEL [...]`: the visitor viewer (renderer/include/vitrine/renderer/viewer.h).
#include "args.h"
#include "command.h"
#include "render_args.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/renderer/viewer.h"

#include <cstdio>

namespace vitrine::app {
namespace {

constexpr std::string_view kUsage = R"(usage: vitrine view MODEL [options]

Shows MODEL (.glb .gltf .ply .obj .stl, or a package folder with master.glb and derived/) in a window,
through the same render path as `vitrine render`: for the same camera and settings a frame on screen
holds the bytes of `vitrine render --format png8`.

  --lod master|mid|low|quad   level to open (package folder, or master.glb with derived/ beside it;
                          quad: derived/quad.glb, the quad-dominant model, triangulated)
  --deviation             open that level's deviation colour map (derived/<lod>_deviation.glb; for
                          the master, master_deviation.glb: the scan coloured by the master's
                          deviation from it); the panel shows its scale in mm
  --channel NAME          shaded (default), basecolor, normal, height, gloss or wireframe
  --kiosk                 fullscreen, no panel, turntable after 20 s idle, home after 90 s; touch and
                          Esc cannot quit; Ctrl+Alt+Q (keyboard) quits
  --fullscreen            fullscreen on the primary monitor
  --no-vsync              MAILBOX (else IMMEDIATE) presentation instead of FIFO
  --no-ui                 no panel and no overlay
  --frames N              render N frames, then exit (tests, benchmarks)
  --screenshot FILE.png   with --frames: write the last frame's swapchain image (png8)
  --auto-lod-ms MS        switch to a lighter level when frames take longer than MS (default 50; 0 off)
  --auto-lod-frames K     ... for K frames in a row (default 30)
  --test-script STEPS     with --frames, comma-separated: resize, minimise (the window), drag (a 100 px
                          left drag), wheel (two notches at the centre), dblclick (frame the
                          centre's surface point), twist (two synthetic touches turn 30 deg),
                          panelshot (the panel's screenshot button at 2x, FILE_panel.png),
                          studio (the panel's environment choice: the built-in studio), esc,
                          chord (Escape or Ctrl+Alt+Q typed at frame 1);
                          see viewer.h
  --kiosk-idle S[,H]      kiosk: turntable after S s idle (default 20), home after H s (default 4.5 S)
  --units mm|cm|m|in      units of a PLY/OBJ/STL model (default mm)
  --size WxH              window size (default 1280x720, made smaller to fit the screen's work area)
  --camera orbit:AZ,EL    the home view (default orbit:0,15, as `vitrine render`); the distance is framed
  --light --env --env-intensity --env-rotation --tonemap --exposure --camera-exposure --msaa
  --subsurface --parallax --anisotropy
                          as for `vitrine render` (see vitrine render --help)

Mouse: left drag orbits, right or middle drag pans, the wheel zooms about the cursor, a double click
frames the point under it. Touch (XInput 2.2): one finger orbits, two pan/pinch, a twist turns the light,
a double tap frames, a three-finger tap goes home. Keys: Tab panel, O overlay, R home, 1/2/3/4 level,
F11 fullscreen, Esc quit.

Exit codes: 0 closed normally, 1 the Vulkan validation layer reported a message (when enabled), 2 bad
input or no display/device.
)";

int run(std::span<const std::string> args) {
    static const OptionSpec spec[] = {
        {"--lod"},        {"--deviation", false}, {"--channel"},      {"--kiosk", false}, {"--fullscreen", false}, {"--no-vsync", false}, {"--no-ui", false},
        {"--frames"},     {"--screenshot"},   {"--auto-lod-ms"},       {"--auto-lod-frames"}, {"--test-script"}, {"--kiosk-idle"},
        {"--units"},      {"--size"},         {"--camera"},            {"--light", true, true}, {"--env"},
        {"--env-intensity"}, {"--env-rotation"}, {"--tonemap"},        {"--exposure"},        {"--camera-exposure"},
        {"--msaa"},       {"--subsurface"},   {"--parallax"},          {"--anisotropy"}};
    auto fail = [](const std::string& m) {
        std::fprintf(stderr, "vitrine view: %s\n", m.c_str());
        return kExitUsage;
    };
    auto parsed = parseArgs(args, spec);
    if (!parsed) return fail(parsed.message() + " (see vitrine view --help)");
    const ParsedArgs& a = *parsed;
    if (a.positional.size() != 1) return fail("expected one MODEL (see vitrine view --help)");
    render::ViewerOptions o;
    o.model = a.positional[0];
    auto settings = parseRenderSettings(a);
    if (!settings) return fail(settings.message());
    o.settings = *settings;
    if (!a.get("--size")) { // render's default (1280x960) does not fit a 1280x800 laptop screen
        o.settings.width = 1280;
        o.settings.height = 720;
        o.fitScreen = true;
    }
    if (o.settings.camera.kind == render::CameraSpec::Kind::Gltf)
        return fail("--camera gltf:N is not available in the viewer, which orbits; use --camera orbit:AZ,EL");
    if (o.settings.camera.distanceMm)
        std::fprintf(stderr, "vitrine view: warning: --camera orbit DIST is ignored; the viewer frames the model\n");
    if (auto l = a.get("--lod")) {
        auto lod = render::parseLod(*l);
        if (!lod) return fail("--lod: expected master, mid, low or quad, got '" + *l + "'");
        o.lod = *lod;
    }
    o.deviation = a.has("--deviation");
    if (auto c = a.get("--channel")) {
        static const char* names[] = {"shaded", "basecolor", "normal", "height", "gloss", "wireframe"};
        o.channel = -1;
        for (int i = 0; i < 6; ++i)
            if (*c == names[i]) o.channel = i;
        if (o.channel < 0) return fail("--channel: expected shaded, basecolor, normal, height, gloss or wireframe, got '" + *c + "'");
    }
    o.kiosk = a.has("--kiosk");
    o.fullscreen = a.has("--fullscreen");
    o.vsync = !a.has("--no-vsync");
    o.ui = !a.has("--no-ui");
    if (auto f = a.get("--frames")) {
        auto n = parseInt(*f, "--frames");
        if (!n) return fail(n.message());
        if (*n < 1) return fail("--frames must be >= 1");
        o.frames = *n;
    }
    if (auto s = a.get("--screenshot")) {
        if (o.frames == 0) return fail("--screenshot needs --frames N");
        o.screenshot = *s;
        if (o.screenshot.extension() != ".png") return fail("--screenshot " + *s + ": the file must end in .png");
    }
    if (auto v = a.get("--auto-lod-ms")) {
        auto x = parseNumber(*v, "--auto-lod-ms");
        if (!x) return fail(x.message());
        if (*x < 0) return fail("--auto-lod-ms must be >= 0");
        o.autoLodMs = *x;
    }
    if (auto v = a.get("--auto-lod-frames")) {
        auto n = parseInt(*v, "--auto-lod-frames");
        if (!n) return fail(n.message());
        if (*n < 1) return fail("--auto-lod-frames must be >= 1");
        o.autoLodFrames = *n;
    }
    if (auto t = a.get("--test-script")) {
        if (o.frames == 0) return fail("--test-script needs --frames N");
        for (const auto& step : split(*t, ','))
            if (step != "resize" && step != "minimise" && step != "drag" && step != "wheel" && step != "dblclick" && step != "twist" &&
                step != "panelshot" && step != "studio" && step != "esc" && step != "chord")
                return fail("--test-script: unknown step '" + step +
                            "' (resize, minimise, drag, wheel, dblclick, twist, panelshot, studio, esc, chord)");
        o.testScript = *t;
    }
    if (auto k = a.get("--kiosk-idle")) {
        auto v = parseNumberList(*k, "--kiosk-idle");
        if (!v) return fail(v.message());
        if (v->empty() || v->size() > 2 || (*v)[0] <= 0) return fail("--kiosk-idle: expected S[,H] with S > 0, got '" + *k + "'");
        o.kioskSettings.idleBeforeTurntableS = (*v)[0];
        o.kioskSettings.idleBeforeHomeS = v->size() == 2 ? (*v)[1] : 4.5 * (*v)[0];
        if (o.kioskSettings.idleBeforeHomeS <= o.kioskSettings.idleBeforeTurntableS)
            return fail("--kiosk-idle: H must be greater than S");
    }
    if (auto u = a.get("--units")) {
        auto mm = unitToMm(*u);
        if (!mm) return fail("--units: " + mm.message());
        o.unitToMm = *mm;
    }
    auto report = render::runViewer(o);
    if (!report) return fail(report.message());
    const auto& r = *report;
    std::printf("viewed %d frames of %s on %s (%ux%u, %s, %d swapchain(s), %d minimised turn(s), GPU %.2f ms, CPU %.2f ms per frame, level %s); touch: %s\n",
                r.frames, o.model.string().c_str(), r.device.c_str(), r.lastExtent.width, r.lastExtent.height, r.presentMode.c_str(),
                r.swapchainCreations, r.minimisedFrames, r.meanGpuMs, r.meanCpuMs, render::lodName(r.finalLod), r.touchNote.c_str());
    std::printf("camera orbit:%.6f,%.6f,%.6f target %.6f,%.6f,%.6f mm\n", r.azimuthDeg, r.elevationDeg, r.distanceMm, r.targetMm.x,
                r.targetMm.y, r.targetMm.z);
    if (r.customLight)
        std::printf("light directional:%.6f,%.6f,%.6f\n", r.lightDirection.x, r.lightDirection.y, r.lightDirection.z);
    if (r.deviationRangeMm > 0) std::printf("deviation map: blue -%g mm (inside) .. white 0 .. red +%g mm (outside)\n", r.deviationRangeMm, r.deviationRangeMm);
    else if (r.deviationRangeMm == 0) std::printf("deviation map (its file gives no scale)\n");
    if (!o.screenshot.empty()) std::printf("screenshot %s\n", o.screenshot.string().c_str());
    if (r.validationMessages > 0) {
        std::fprintf(stderr, "vitrine view: the Vulkan validation layer reported %d message(s)\n", r.validationMessages);
        return kExitCheckFailed;
    }
    return kExitOk;
}

const Registrar kRegistrar({"view", "show a model or package in a window (mouse, touch, kiosk mode)", kUsage, &run});

} // namespace
} // namespace vitrine::app
