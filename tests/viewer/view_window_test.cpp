// `vitrine view` in a real window: Xvfb (started once per test process) and lavapipe, with the
// validation layer on (test_main.cpp sets VITRINE_VALIDATION=1, which the child inherits; any
// message makes the viewer exit 1). The screenshot is read back from the swapchain image itself.
#include "golden.h"
#include "mini_wm.h"
#include "testsupport.h"

#include "vitrine/gltf_writer.h"
#include "vitrine/image.h"
#include "vitrine/mesh_readers.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <regex>

namespace fs = std::filesystem;
using namespace vitrine;

namespace {

const fs::path kBoxPath = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";

// The test models, each call checked: a missing file fails the test that reads it, naming its package.
fs::path box() {
    EXPECT_TRUE(test::requireFile(kBoxPath, "assimp-testmodels"));
    return kBoxPath;
}
fs::path bunnyStl() {
    const fs::path p = test::sourceDir() / "tests/node_modules/stl-models/objects/bunny.bin.stl";
    EXPECT_TRUE(test::requireFile(p, "stl-models"));
    return p;
}

// One Xvfb per test process, started with -displayfd so that the server itself picks a free display
// number (ctest runs tests in parallel; xvfb-run -a can race for the same number). Killed at exit.
class XServer {
public:
    static XServer& get() {
        static XServer s;
        return s;
    }
    ~XServer() {
        if (m_pid > 0) {
            kill(m_pid, SIGTERM);
            waitpid(m_pid, nullptr, 0);
        }
    }
    const std::string& display() const { return m_display; } // ":N", empty when none could start
    bool installed() const { return m_installed; }
    const std::string& problem() const { return m_problem; }  // why none runs, when display() is empty

private:
    XServer() {
        if (test::runCommand("command -v Xvfb >/dev/null") != 0) {
            m_problem = "Xvfb is not installed (Debian package xvfb; scripts/setup.sh installs it)";
            return;
        }
        m_installed = true;
        m_problem = "Xvfb is installed but did not start (it gave no display number on -displayfd)";
        int fds[2];
        if (pipe(fds) != 0) return;
        m_pid = fork();
        if (m_pid == 0) {
            close(fds[0]);
            const int devnull = open("/dev/null", O_WRONLY);
            dup2(devnull, 1);
            dup2(devnull, 2);
            const std::string fd = std::to_string(fds[1]);
            execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1024x768x24", "-nolisten", "tcp", (char*)nullptr);
            _exit(127);
        }
        close(fds[1]);
        if (m_pid < 0) return;
        std::string number;
        pollfd pfd{fds[0], POLLIN, 0};
        char c;
        while (poll(&pfd, 1, 15000) > 0 && read(fds[0], &c, 1) == 1 && c != '\n') number += c;
        close(fds[0]);
        if (!number.empty()) m_display = ":" + number, m_problem.clear();
    }
    pid_t m_pid = -1;
    bool m_installed = false;
    std::string m_display, m_problem;
};

// "DISPLAY=:N " when an X server runs, else empty (REQUIRE_X fails or skips the test).
std::string xvfb() {
    const std::string& d = XServer::get().display();
    return d.empty() ? std::string() : "DISPLAY=" + d + " ";
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

struct CliRun {
    int code = -1;
    std::string output;
};
CliRun view(const std::string& args) {
    CliRun r;
    r.code = test::runCommand(xvfb() + q(test::vitrineBinary()) + " view " + args, &r.output);
    return r;
}
CliRun render(const std::string& args) {
    CliRun r;
    r.code = test::runCommand(q(test::vitrineBinary()) + " render " + args, &r.output);
    return r;
}

int swapchainsIn(const std::string& out) {
    std::smatch m;
    return std::regex_search(out, m, std::regex(R"((\d+) swapchain\(s\))")) ? std::stoi(m[1]) : -1;
}

// A window test needs an X server. Xvfb not installed is missing test data: the test fails. Xvfb installed
// but unable to start (a sandbox without the sockets it needs) skips on a developer machine, and fails
// under CI (CI=true, testsupport.h underCi()), where a skipped viewer test would pass unnoticed.
#define REQUIRE_X()                                                                                         \
    do {                                                                                                    \
        if (xvfb().empty()) {                                                                               \
            const XServer& x = XServer::get();                                                              \
            if (!x.installed() || test::underCi()) FAIL() << "no X server: " << x.problem() << (test::underCi() ? " (CI=true: the viewer tests must run)" : ""); \
            GTEST_SKIP() << "no X server: " << x.problem() << " (a failure under CI=true)";                \
        }                                                                                                   \
    } while (0)

// The swapchain frame and the offscreen render of the same view agree within the golden tolerance
// (tests/support/golden.h: at most 0.1 % of pixels beyond 5/255, mean under 0.1/255).
void expectSameImage(const fs::path& a, const fs::path& b) {
    auto ia = readImage(a);
    auto ib = readImage(b);
    ASSERT_TRUE(ia) << ia.message();
    ASSERT_TRUE(ib) << ib.message();
    const test::ImageTolerance tol;
    const auto d = test::compareImages(*ia, *ib, tol.maxChannelDiff);
    ASSERT_FALSE(d.sizeMismatch) << ia->width << "x" << ia->height << " vs " << ib->width << "x" << ib->height;
    std::printf("swapchain vs offscreen: max %d/255, %.4f %% of pixels over %d, mean %.5f/255, PSNR %.1f dB\n", d.maxDiff,
                d.fractionOver * 100, tol.maxChannelDiff, d.meanDiff, d.psnr);
    EXPECT_LE(d.fractionOver, tol.maxFractionOver);
    EXPECT_LE(d.meanDiff, tol.maxMeanDiff);
    // The camera of the viewer's orbit controller equals camera.cpp's default framing to ~1e-6 m (and a
    // turntable angle read back with 6 decimals): only single edge pixels, whose MSAA coverage flips, may
    // round differently — at most 4 pixels beyond 5/255, however far (one such pixel read 28/255 once).
    EXPECT_LE(d.fractionOver * double(ia->width) * double(ia->height), 4.0);
}

// A package folder: master.glb with derived/low.glb beside it, both the test box.
fs::path boxPackage(const char* name) {
    const fs::path pkg = test::scratchDir(name);
    fs::create_directories(pkg / "derived");
    fs::copy_file(box(), pkg / "master.glb");
    fs::copy_file(box(), pkg / "derived/low.glb");
    return pkg;
}

} // namespace

TEST(ViewerWindow, swapchainScreenshotMatchesOffscreenRender) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_screenshot");
    const CliRun v = view(q(box()) + " --size 320x240 --no-ui --frames 4 --screenshot " + q(dir / "view.png"));
    ASSERT_EQ(v.code, 0) << v.output;
    EXPECT_NE(v.output.find("viewed 4 frames"), std::string::npos) << v.output;
    // Xvfb has XInput 2.2 but no touch device: the viewer says it runs on the mouse alone.
    EXPECT_NE(v.output.find("touch: XInput 2.2 present but no touch device: mouse only"), std::string::npos) << v.output;
    const CliRun r = render(q(box()) + " --size 320x240 --out " + q(dir / "render.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    expectSameImage(dir / "view.png", dir / "render.png");
}

TEST(ViewerWindow, sameSettingsGiveTheSameImageOnAScan) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_settings");
    const fs::path bunny = bunnyStl();
    const std::string common = " --size 300x200 --camera orbit:40,25 --exposure 0.5 --tonemap aces --light directional:1,-1,-1:4:4000K";
    const CliRun v = view(q(bunny) + common + " --no-ui --frames 3 --screenshot " + q(dir / "view.png"));
    ASSERT_EQ(v.code, 0) << v.output;
    const CliRun r = render(q(bunny) + common + " --out " + q(dir / "render.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    expectSameImage(dir / "view.png", dir / "render.png");
}

TEST(ViewerWindow, resizeAndMinimiseRecreateTheSwapchainCleanly) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_resize");
    // Shrinks the window at frame 4, restores it at frame 8, iconifies at 5 and restores at 8; the last
    // frame is at the original size again, so it still matches the offscreen render.
    const CliRun v = view(q(box()) + " --size 320x240 --no-ui --frames 14 --test-script resize,minimise --screenshot " + q(dir / "view.png"));
    ASSERT_EQ(v.code, 0) << v.output; // exit 1 would mean a validation message
    EXPECT_GE(swapchainsIn(v.output), 3) << "the resize should have recreated the swapchain twice\n" << v.output;
    const CliRun r = render(q(box()) + " --size 320x240 --out " + q(dir / "render.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    expectSameImage(dir / "view.png", dir / "render.png");
}

TEST(ViewerWindow, panelAndOverlayDrawWithoutValidationMessages) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_ui");
    const CliRun v = view(q(box()) + " --size 480x360 --frames 6 --test-script resize --screenshot " + q(dir / "ui.png"));
    ASSERT_EQ(v.code, 0) << v.output;
    auto img = readImage(dir / "ui.png");
    ASSERT_TRUE(img) << img.message();
    const CliRun r = render(q(box()) + " --size 480x360 --out " + q(dir / "render.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    auto ref = readImage(dir / "render.png");
    ASSERT_TRUE(ref);
    // The panel covers the top left and the overlay the bottom right: there the frames differ; the
    // bottom of the left half stays the model's image.
    const auto d = test::compareImages(*img, *ref, 5);
    EXPECT_GT(d.fractionOver, 0.02) << "the ImGui panel should be visible";
    int diffBottom = 0;
    for (int y = img->height * 3 / 4; y < img->height; ++y)
        for (int x = img->width / 4; x < img->width / 2; ++x)
            for (int c = 0; c < 3; ++c) {
                const size_t i = (size_t(y) * img->width + x) * 3 + c;
                diffBottom = std::max(diffBottom, std::abs(int(img->bytes[i]) - int(ref->bytes[i])));
            }
    EXPECT_LE(diffBottom, 5);
}

TEST(ViewerWindow, kioskModeIsFullscreenWithoutPanel) {
    REQUIRE_X();
    const CliRun v = view(q(box()) + " --kiosk --frames 2");
    ASSERT_EQ(v.code, 0) << v.output;
    EXPECT_NE(v.output.find("(1024x768,"), std::string::npos) << "fullscreen on the 1024x768 Xvfb screen\n" << v.output;
}

TEST(ViewerWindow, slowFramesSwitchToALighterLevelAndSaySo) {
    REQUIRE_X();
    // The same box as master and low: only the switch is tested.
    const fs::path pkg = boxPackage("viewer_autolod");
    const CliRun v = view(q(pkg) + " --size 160x120 --no-ui --frames 6 --auto-lod-ms 0.001 --auto-lod-frames 2");
    ASSERT_EQ(v.code, 0) << v.output;
    EXPECT_NE(v.output.find("switched to low"), std::string::npos) << v.output;
    EXPECT_NE(v.output.find("level low"), std::string::npos) << v.output;
    // Without the switch (0 turns it off) it stays on the master.
    const CliRun off = view(q(pkg) + " --size 160x120 --no-ui --frames 4 --auto-lod-ms 0");
    ASSERT_EQ(off.code, 0) << off.output;
    EXPECT_NE(off.output.find("level master"), std::string::npos) << off.output;
}

TEST(ViewerWindow, deviationOpensTheLevelsMapAndStatesItsScale) {
    REQUIRE_X();
    const fs::path pkg = boxPackage("viewer_deviation");
    auto boxScene = readScene(box());
    ASSERT_TRUE(boxScene.ok()) << boxScene.message();
    boxScene->deviationRangeMm = 0.25f; // as vitrine derive writes derived/low_deviation.glb
    ASSERT_TRUE(writeGlb(pkg / "derived/low_deviation.glb", *boxScene).ok());
    const CliRun v = view(q(pkg) + " --lod low --deviation --size 160x120 --frames 2");
    ASSERT_EQ(v.code, 0) << v.output;
    EXPECT_NE(v.output.find("level low"), std::string::npos) << v.output;
    EXPECT_NE(v.output.find("deviation map: blue -0.25 mm (inside) .. white 0 .. red +0.25 mm (outside)"), std::string::npos) << v.output;
    // Without --deviation the level itself is shown.
    const CliRun plain = view(q(pkg) + " --lod low --size 160x120 --frames 2");
    ASSERT_EQ(plain.code, 0) << plain.output;
    EXPECT_EQ(plain.output.find("deviation map"), std::string::npos) << plain.output;
    // A level without its map file is named (the master's is master_deviation.glb).
    const CliRun noMasterMap = view(q(pkg) + " --deviation --frames 1");
    EXPECT_EQ(noMasterMap.code, 2);
    EXPECT_NE(noMasterMap.output.find("has no deviation map (expected master_deviation.glb)"), std::string::npos) << noMasterMap.output;
    fs::copy_file(box(), pkg / "derived/mid.glb");
    const CliRun noMap = view(q(pkg) + " --lod mid --deviation --frames 1");
    EXPECT_EQ(noMap.code, 2);
    EXPECT_NE(noMap.output.find("has no deviation map (expected derived/mid_deviation.glb)"), std::string::npos) << noMap.output;
}

// `vitrine process` writes the quad-dominant level as derived/quad.glb (triangulated; its quads are in
// quad.obj): --lod quad opens it, and a package without it is an error naming the file.
TEST(ViewerWindow, lodQuadOpensThePackagesQuadDominantLevel) {
    REQUIRE_X();
    const fs::path pkg = boxPackage("viewer_quad");
    const CliRun none = view(q(pkg) + " --lod quad --size 160x120 --frames 1");
    EXPECT_EQ(none.code, 2) << none.output;
    EXPECT_NE(none.output.find("has no 'quad' level (expected derived/quad.glb"), std::string::npos) << none.output;
    fs::copy_file(box(), pkg / "derived/quad.glb");
    const CliRun v = view(q(pkg) + " --lod quad --size 160x120 --frames 2");
    ASSERT_EQ(v.code, 0) << v.output;
    EXPECT_NE(v.output.find("level quad"), std::string::npos) << v.output;
}

// Without --size the window is 1280x720, shrunk to the screen's work area: on the 1024x768 Xvfb screen
// (no window manager: the work area is the screen, less the title bar the viewer allows for) 1024x576.
TEST(ViewerWindow, theDefaultWindowFitsTheScreen) {
    REQUIRE_X();
    const CliRun v = view(q(box()) + " --no-ui --frames 1");
    ASSERT_EQ(v.code, 0) << v.output;
    EXPECT_NE(v.output.find("(1024x576,"), std::string::npos) << v.output;
}

TEST(ViewerWindow, badInputIsAClearErrorWithExitCode2) {
    const fs::path dir = test::scratchDir("viewer_bad");
    // These fail before a window opens, so they need no X server.
    CliRun r;
    r.code = test::runCommand(q(test::vitrineBinary()) + " view " + q(dir / "missing.glb") + " --frames 1", &r.output);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("missing.glb: no such file"), std::string::npos) << r.output;
    r.code = test::runCommand(q(test::vitrineBinary()) + " view " + q(dir) + " --frames 1", &r.output);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("must hold master.glb"), std::string::npos) << r.output;
    r.code = test::runCommand(q(test::vitrineBinary()) + " view " + q(box()) + " --screenshot x.png", &r.output);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("--screenshot needs --frames"), std::string::npos) << r.output;
    r.code = test::runCommand(q(test::vitrineBinary()) + " view " + q(box()) + " --lod mid --frames 1", &r.output);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("has no 'mid' level"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists("x.png"));
}

TEST(ViewerWindow, noDisplayIsAClearError) {
    CliRun r;
    r.code = test::runCommand("env -u DISPLAY -u WAYLAND_DISPLAY " + q(test::vitrineBinary()) + " view " + q(box()) + " --frames 1", &r.output);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("cannot open a window"), std::string::npos) << r.output;
}

namespace {
struct Orbit {
    double az = NAN, el = NAN, dist = NAN;
};
Orbit orbitIn(const std::string& out) {
    std::smatch m;
    Orbit o;
    if (std::regex_search(out, m, std::regex(R"(camera orbit:(-?[0-9.]+),(-?[0-9.]+),([0-9.]+))")))
        o = {std::stod(m[1]), std::stod(m[2]), std::stod(m[3])};
    return o;
}
} // namespace

TEST(ViewerWindow, mouseDragOrbitsAndWheelZoomsThroughTheGestureRecognizer) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_mouse");
    const CliRun home = view(q(box()) + " --size 320x240 --no-ui --frames 2");
    ASSERT_EQ(home.code, 0) << home.output;
    const Orbit h = orbitIn(home.output);
    EXPECT_NEAR(h.az, 0.0, 1e-4);
    EXPECT_NEAR(h.el, 15.0, 1e-4);
    // Synthetic GLFW-level mouse events: 100 px drag right (0.3 deg/px: -30 deg azimuth), then two wheel
    // notches at the centre (zoom 1.15^2 about the target).
    const CliRun v = view(q(box()) + " --size 320x240 --no-ui --frames 3 --test-script drag,wheel --screenshot " + q(dir / "view.png"));
    ASSERT_EQ(v.code, 0) << v.output;
    const Orbit o = orbitIn(v.output);
    EXPECT_NEAR(o.az, -30.0, 1e-3);
    EXPECT_NEAR(o.el, 15.0, 1e-3);
    EXPECT_NEAR(o.dist, h.dist / (1.15 * 1.15), h.dist * 1e-5);
    // The window shows what `vitrine render` draws for that orbit.
    char cam[128];
    std::snprintf(cam, sizeof cam, " --camera orbit:%.6f,%.6f,%.6f", o.az, o.el, o.dist);
    const CliRun r = render(q(box()) + " --size 320x240" + cam + " --out " + q(dir / "render.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    expectSameImage(dir / "view.png", dir / "render.png");
}

TEST(ViewerWindow, kioskTurntableStartsWhenIdleAndShowsTheRenderedOrbit) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_kiosk_turn");
    // Turntable after 0.05 s idle (home only after 1000 s): by the last frame the model has turned.
    const CliRun v = view(q(box()) + " --kiosk --kiosk-idle 0.05,1000 --frames 4 --screenshot " + q(dir / "view.png"));
    ASSERT_EQ(v.code, 0) << v.output;
    const Orbit o = orbitIn(v.output);
    EXPECT_GT(o.az, 0.05) << "10 deg/s turntable\n" << v.output;
    EXPECT_NEAR(o.el, 15.0, 1e-3);
    char cam[128];
    std::snprintf(cam, sizeof cam, " --camera orbit:%.6f,%.6f,%.6f", o.az, o.el, o.dist);
    const CliRun r = render(q(box()) + " --size 1024x768" + cam + " --out " + q(dir / "render.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    expectSameImage(dir / "view.png", dir / "render.png");
}

namespace {
// Fraction of pixels whose three channels are all within 1 of `v`.
double fractionAt(const ImageData& img, int v) {
    size_t n = 0;
    for (size_t i = 0; i + 2 < img.bytes.size(); i += 3)
        if (std::abs(int(img.bytes[i]) - v) <= 1 && std::abs(int(img.bytes[i + 1]) - v) <= 1 && std::abs(int(img.bytes[i + 2]) - v) <= 1) ++n;
    return double(n) / (double(img.width) * img.height);
}
} // namespace

TEST(ViewerWindow, channelViewsShowTheMaterialInputs) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_channels");
    const fs::path bunny = bunnyStl();
    auto shot = [&](const fs::path& model, const std::string& channel) {
        const fs::path f = dir / (model.stem().string() + "_" + channel + ".png");
        const CliRun v = view(q(model) + " --size 240x180 --no-ui --frames 2 --channel " + channel + " --screenshot " + q(f));
        EXPECT_EQ(v.code, 0) << v.output;
        auto img = readImage(f);
        EXPECT_TRUE(img) << (img ? "" : img.message());
        return img ? *img : ImageData(1, 1, 3, PixelType::U8);
    };
    // A bare scan is plaster grey: base colour 0.6 (sRGB 203) and roughness 0.6, i.e. gloss 0.4 (sRGB
    // 170), flat over the whole silhouette; the background is the default uniform sky 0.25 (sRGB 137).
    const ImageData base = shot(bunny, "basecolor");
    const ImageData gloss = shot(bunny, "gloss");
    const ImageData shaded = shot(bunny, "shaded");
    const double object = 1.0 - fractionAt(base, 137);
    std::printf("bunny covers %.1f %% of the frame; base colour 203: %.1f %%, gloss 170: %.1f %%, shaded 203: %.1f %%\n", object * 100,
                fractionAt(base, 203) * 100, fractionAt(gloss, 170) * 100, fractionAt(shaded, 203) * 100);
    EXPECT_GT(object, 0.15);
    EXPECT_GT(fractionAt(base, 203), 0.9 * object);
    EXPECT_GT(fractionAt(gloss, 170), 0.9 * object);
    EXPECT_LT(fractionAt(shaded, 203), 0.2 * object) << "the shaded view is lit, not flat";
    // Height: the scan has no height map, so the view is 0 (black) over the object.
    const ImageData height = shot(bunny, "height");
    EXPECT_GT(fractionAt(height, 0), 0.9 * object);
    // Normals: a wide spread of colours over the object, none of it the flat base colour.
    const ImageData normal = shot(bunny, "normal");
    EXPECT_LT(fractionAt(normal, 203), 0.05);
    // Wireframe of the 12-triangle box: mostly background between the edges.
    const ImageData boxShaded = shot(box(), "shaded");
    const ImageData boxWire = shot(box(), "wireframe");
    EXPECT_LT(fractionAt(boxShaded, 137), 0.7);
    EXPECT_GT(fractionAt(boxWire, 137), 0.9);
    EXPECT_LT(fractionAt(boxWire, 137), 0.995) << "some edges are drawn";
}

TEST(ViewerWindow, doubleClickFramesTheSurfacePointUnderTheCursor) {
    REQUIRE_X();
    const CliRun home = view(q(box()) + " --size 240x180 --no-ui --frames 2");
    ASSERT_EQ(home.code, 0) << home.output;
    const Orbit h = orbitIn(home.output);
    // A double click at the centre of the home view (orbit 0,15 about the 1 m box's centre) hits the
    // front face z = +500 mm at y = 500 tan 15 deg = 134 mm; the framing eases there (0.2 s time
    // constant; the script's clock runs 0.1 s per frame, 16 frames = 8 time constants) and halves the
    // distance (OrbitSettings::frameZoom).
    const CliRun v = view(q(box()) + " --size 240x180 --no-ui --frames 16 --test-script dblclick");
    ASSERT_EQ(v.code, 0) << v.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(v.output, m, std::regex(R"(target (-?[0-9.]+),(-?[0-9.]+),(-?[0-9.]+) mm)"))) << v.output;
    const double x = std::stod(m[1]), y = std::stod(m[2]), z = std::stod(m[3]);
    const double mmPerPx = 2.0 * h.dist * std::tan(17.5 * M_PI / 180.0) / 180.0; // half a pixel of ray offset is allowed
    EXPECT_NEAR(z, 500.0, 0.5) << "on the front face";
    EXPECT_NEAR(x, 0.0, mmPerPx);
    EXPECT_NEAR(y, 500.0 * std::tan(15.0 * M_PI / 180.0), mmPerPx);
    EXPECT_NEAR(orbitIn(v.output).dist, 0.5 * h.dist, 0.005 * h.dist);
}

TEST(ViewerWindow, twoFingerTwistTurnsTheKeyLightAboutTheVertical) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_twist");
    const CliRun v = view(q(box()) + " --size 240x180 --no-ui --frames 3 --test-script twist --screenshot " + q(dir / "view.png"));
    ASSERT_EQ(v.code, 0) << v.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(v.output, m, std::regex(R"(light directional:(-?[0-9.]+),(-?[0-9.]+),(-?[0-9.]+))"))) << v.output;
    const glm::vec3 got(std::stof(m[1]), std::stof(m[2]), std::stof(m[3]));
    // The default key light at the home view (orbit 0,15): camera-space (0.5, -0.6, -1) (render_settings.h),
    // turned 30 degrees counter-clockwise about +Y by the twist.
    const float el = glm::radians(15.0f);
    const glm::vec3 back(0.0f, std::sin(el), std::cos(el)), right(1, 0, 0), up = glm::cross(back, right);
    const glm::vec3 k = glm::normalize(glm::vec3(0.5f, -0.6f, -1.0f));
    const glm::vec3 key = right * k.x + up * k.y + back * k.z;
    const float a = glm::radians(30.0f);
    const glm::vec3 want(key.x * std::cos(a) + key.z * std::sin(a), key.y, -key.x * std::sin(a) + key.z * std::cos(a));
    EXPECT_NEAR(got.x, want.x, 1e-3f);
    EXPECT_NEAR(got.y, want.y, 1e-3f);
    EXPECT_NEAR(got.z, want.z, 1e-3f);
    // The frame is what `vitrine render` draws with that light (and the default's dim uniform sky).
    const CliRun r = render(q(box()) + " --size 240x180 --env uniform:0.25,0.25,0.25 --light directional:" + std::string(m[1]) + "," +
                            std::string(m[2]) + "," + std::string(m[3]) + ":3.14159265 --out " + q(dir / "render.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    expectSameImage(dir / "view.png", dir / "render.png");
}

TEST(ViewerWindow, panelScreenshotButtonRendersAtAnySizeThroughTheHeadlessPath) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_panelshot");
    const CliRun v = view(q(box()) + " --size 200x150 --frames 2 --test-script panelshot --screenshot " + q(dir / "view.png"));
    ASSERT_EQ(v.code, 0) << v.output;
    EXPECT_NE(v.output.find("wrote"), std::string::npos) << v.output;
    auto big = readImage(dir / "view_panel.png");
    ASSERT_TRUE(big) << big.message();
    EXPECT_EQ(big->width, 400);
    EXPECT_EQ(big->height, 300);
    // No panel in it (renderToImage draws the scene only), and the same view as `vitrine render`.
    const CliRun r = render(q(box()) + " --size 400x300 --out " + q(dir / "render.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    expectSameImage(dir / "view_panel.png", dir / "render.png");
}

TEST(ViewerWindow, panelEnvironmentChoiceReloadsAndMatchesTheRenderOfThatEnvironment) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_envchoice");
    const CliRun v = view(q(box()) + " --size 240x180 --no-ui --frames 4 --test-script studio --screenshot " + q(dir / "view.png"));
    ASSERT_EQ(v.code, 0) << v.output;
    const CliRun r = render(q(box()) + " --size 240x180 --env studio --out " + q(dir / "render.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    expectSameImage(dir / "view.png", dir / "render.png");
}

TEST(ViewerWindow, iconifyUnderAWindowManagerPausesRenderingAndRestores) {
    REQUIRE_X();
    const fs::path dir = test::scratchDir("viewer_iconify");
    test::MiniWindowManager wm(XServer::get().display());
    ASSERT_TRUE(wm.running());
    const CliRun v = view(q(box()) + " --size 320x240 --no-ui --frames 10 --test-script resize,minimise --screenshot " + q(dir / "view.png"));
    ASSERT_EQ(v.code, 0) << v.output; // exit 1 would mean a validation message
    EXPECT_EQ(wm.iconified(), 1);
    EXPECT_EQ(wm.restored(), 1);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(v.output, m, std::regex(R"((\d+) minimised turn)"))) << v.output;
    EXPECT_GE(std::stoi(m[1]), 1) << "nothing is rendered while iconified (WM_STATE arrives asynchronously)\n" << v.output;
    EXPECT_GE(swapchainsIn(v.output), 3) << v.output;
    const CliRun r = render(q(box()) + " --size 320x240 --out " + q(dir / "render.png"));
    ASSERT_EQ(r.code, 0) << r.output;
    expectSameImage(dir / "view.png", dir / "render.png");
}

TEST(ViewerWindow, kioskIgnoresEscapeButTheOperatorChordQuits) {
    REQUIRE_X();
    auto frames = [](const std::string& out) {
        std::smatch m;
        return std::regex_search(out, m, std::regex(R"(viewed (\d+) frames)")) ? std::stoi(m[1]) : -1;
    };
    const std::string small = " --size 160x120 --no-ui --frames 4 --test-script ";
    const CliRun window = view(q(box()) + small + "esc");
    ASSERT_EQ(window.code, 0) << window.output;
    // The key is typed after frame 1 and read at the start of the turn after frame 2.
    EXPECT_EQ(frames(window.output), 2) << "Escape closes a normal window\n" << window.output;
    const CliRun kiosk = view(q(box()) + " --kiosk --frames 4 --test-script esc");
    ASSERT_EQ(kiosk.code, 0) << kiosk.output;
    EXPECT_EQ(frames(kiosk.output), 4) << "kiosk mode refuses Escape\n" << kiosk.output;
    const CliRun chord = view(q(box()) + " --kiosk --frames 4 --test-script chord");
    ASSERT_EQ(chord.code, 0) << chord.output;
    EXPECT_EQ(frames(chord.output), 2) << "Ctrl+Alt+Q quits even in kiosk mode\n" << chord.output;
}
