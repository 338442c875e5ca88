// The default neutral studio environment as a file in assets/ (issue 3, "Lights"): assets/studio/studio.exr
// holds exactly the built-in studio (renderer/environment.cpp, studioEnvironment), so `--env studio` and
// `--env assets/studio/studio.exr` light a scene alike, and other tools can use the same studio.
// VITRINE_UPDATE_GOLDENS=1 rewrites the file from the code (scripts/update-goldens.sh StudioAsset).
#include "golden.h"
#include "testsupport.h"

#include "vitrine/renderer/environment.h"

#include <gtest/gtest.h>


namespace vitrine {
namespace {

TEST(StudioAsset, fileInAssetsIsTheBuiltInStudioExactly) {
    const ImageData built = render::studioEnvironment();
    const auto path = test::sourceDir() / "assets/studio/studio.exr";
    switch (test::goldenUpdateMode()) {
    case test::GoldenUpdate::RefusedUnderCi: FAIL() << test::goldenUpdateRefused(path.string()).message();
    case test::GoldenUpdate::Write:
        std::filesystem::create_directories(path.parent_path());
        ASSERT_TRUE(writeImage(path, built));
        test::reportGoldenWritten(path, "the built-in studio");
        break;
    case test::GoldenUpdate::Off: break;
    }
    auto file = readImage(path);
    ASSERT_TRUE(file) << file.message();
    ASSERT_EQ(file->width, built.width);
    ASSERT_EQ(file->height, built.height);
    ASSERT_GE(file->channels, 3);
    double maxDiff = 0;
    for (int y = 0; y < built.height; ++y)
        for (int x = 0; x < built.width; ++x) {
            for (int c = 0; c < 3; ++c) maxDiff = std::max(maxDiff, double(std::abs(file->get(x, y, c) - built.get(x, y, c))));
            EXPECT_EQ(file->get(x, y, 0), file->get(x, y, 1)); // achromatic: R = G = B
            EXPECT_EQ(file->get(x, y, 1), file->get(x, y, 2));
        }
    EXPECT_EQ(maxDiff, 0.0) << "assets/studio/studio.exr differs from studioEnvironment(); regenerate with scripts/update-goldens.sh StudioAsset";
}

} // namespace
} // namespace vitrine
