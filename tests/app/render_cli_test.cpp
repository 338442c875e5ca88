// `vitrine render` as a user runs it: outputs, exit codes and messages for bad input.
#include "testsupport.h"

#include "vitrine/colour.h"
#include "vitrine/image.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace vitrine;
namespace fs = std::filesystem;

namespace {

const std::string kBunny = (test::sourceDir() / "assets" / "bunny" / "bunny.stl").string();
const std::string kBox = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";

int runVitrine(const std::string& args, std::string* out = nullptr) {
    return test::runCommand(test::vitrineBinary().string() + " " + args, out);
}

bool noTemporaries(const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) return false;
    return true;
}

} // namespace

TEST(RenderCli, rendersTheSampleScanToPngOfTheRequestedSize) {
    const fs::path dir = test::scratchDir("cli_render");
    std::string out;
    ASSERT_EQ(runVitrine("render " + kBunny + " --out " + (dir / "b.png").string() + " --size 96x72", &out), 0) << out;
    auto img = readImage(dir / "b.png");
    ASSERT_TRUE(img.ok()) << img.message();
    EXPECT_EQ(img->width, 96);
    EXPECT_EQ(img->height, 72);
    EXPECT_EQ(img->type, PixelType::U8);
    // The bunny covers the centre; the corner is the default ambient background (radiance 0.25).
    EXPECT_NEAR(img->get(0, 0, 0), colour::srgbEncode(0.25), 0.5 / 255.0);
    EXPECT_GT(std::abs(img->get(48, 40, 0) - img->get(0, 0, 0)), 0.05f);
    EXPECT_TRUE(noTemporaries(dir));
}

TEST(RenderCli, writesSixteenBitPngAndLinearExr) {
    ASSERT_TRUE(test::requireFile(kBox, "assimp-testmodels"));
    const fs::path dir = test::scratchDir("cli_formats");
    std::string out;
    ASSERT_EQ(runVitrine("render " + kBox + " --size 32x24 --format png16 --out " + (dir / "b16.png").string(), &out), 0) << out;
    ASSERT_EQ(runVitrine("render " + kBox + " --size 32x24 --format exr --exposure 1 --env uniform:0.5,0.5,0.5 --out " +
                      (dir / "b.exr").string(), &out), 0) << out;
    auto png = readImage(dir / "b16.png");
    auto exr = readImage(dir / "b.exr");
    ASSERT_TRUE(png.ok() && exr.ok());
    EXPECT_EQ(png->type, PixelType::U16);
    EXPECT_EQ(exr->type, PixelType::F32);
    // EXR holds 2^EV * radiance, unclamped: the background is 2 * 0.5.
    EXPECT_NEAR(exr->get(0, 0, 1), 1.0f, 1e-3f);
}

TEST(RenderCli, usesTheFilesCameraOrAnOrbit) {
    ASSERT_TRUE(test::requireFile(kBox, "assimp-testmodels"));
    const fs::path dir = test::scratchDir("cli_camera");
    std::string out;
    EXPECT_EQ(runVitrine("render " + kBox + " --size 32x24 --camera orbit:45,30 --out " + (dir / "a.png").string(), &out), 0) << out;
    EXPECT_EQ(runVitrine("render " + kBox + " --size 32x24 --camera orbit:45,30,4000 --out " + (dir / "b.png").string(), &out), 0) << out;
    auto a = readImage(dir / "a.png"), b = readImage(dir / "b.png");
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_NE(a->bytes, b->bytes); // a farther camera makes a smaller box
    EXPECT_EQ(runVitrine("render " + kBox + " --camera gltf:0 --out " + (dir / "c.png").string(), &out), 2);
    EXPECT_NE(out.find("no camera 0"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir / "c.png"));
}

TEST(RenderCli, rejectsBadFlagsWithUsageExitCode) {
    const fs::path dir = test::scratchDir("cli_badflags");
    const std::string png = (dir / "x.png").string();
    struct Case {
        std::string args, message;
    } cases[] = {
        {"render " + kBunny, "--out"},
        {"render " + kBunny + " --out " + png + " --size 0x10", "--size"},
        {"render " + kBunny + " --out " + png + " --size 100", "WxH"},
        {"render " + kBunny + " --out " + png + " --camera orbit:1", "2 or 3 numbers"},
        {"render " + kBunny + " --out " + png + " --camera orbit:nan,0", "not a finite number"},
        {"render " + kBunny + " --out " + png + " --light directional:0,0,0:3", "must not be zero"},
        {"render " + kBunny + " --out " + png + " --light point:0,0,1:3", "directional:"},
        {"render " + kBunny + " --out " + png + " --tonemap filmic", "--tonemap"},
        {"render " + kBunny + " --out " + png + " --format jpeg", "--format"},
        {"render " + kBunny + " --out " + png + " --format exr", ".exr"},
        {"render " + kBunny + " --out " + png + " --wibble", "unknown option '--wibble'"},
        {"render " + kBunny + " --out " + png + " --env /nonexistent/sky.hdr", "/nonexistent/sky.hdr"},
        {"render /nonexistent/model.glb --out " + png, "/nonexistent/model.glb"},
    };
    for (const auto& c : cases) {
        std::string out;
        EXPECT_EQ(runVitrine(c.args, &out), 2) << c.args << "\n" << out;
        EXPECT_NE(out.find(c.message), std::string::npos) << c.args << "\nprinted: " << out;
    }
    EXPECT_FALSE(fs::exists(png));
    EXPECT_TRUE(noTemporaries(dir));
}

TEST(RenderCli, rejectsMalformedModelFiles) {
    const fs::path dir = test::scratchDir("cli_badmodel");
    test::writeText(dir / "broken.glb", "glTF-but-not-really");
    test::writeText(dir / "empty.stl", "");
    for (const char* f : {"broken.glb", "empty.stl"}) {
        std::string out;
        EXPECT_EQ(runVitrine("render " + (dir / f).string() + " --out " + (dir / "x.png").string(), &out), 2) << out;
        EXPECT_NE(out.find((dir / f).string()), std::string::npos) << out;
    }
    EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(RenderCli, helpDocumentsEveryOption) {
    std::string out;
    ASSERT_EQ(runVitrine("render --help", &out), 0);
    for (const char* o : {"--size", "--camera", "--light", "--env", "--tonemap", "--exposure", "--format"})
        EXPECT_NE(out.find(o), std::string::npos) << o;
    EXPECT_EQ(runVitrine("no-such-command", &out), 2);
}
