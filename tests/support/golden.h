#pragma once
// Golden-image comparison for render tests (in the manner of Filament's renderdiff).
// Goldens live in tests/goldens/NAME.png and change only through scripts/update-goldens.sh, which
// sets VITRINE_UPDATE_GOLDENS=1; then matchesGolden() writes the golden instead of comparing, and prints
// the path of every golden it wrote (with how much it changed), so that a variable leaking into the
// environment cannot rewrite goldens unnoticed. Under CI (CI=true, testsupport.h underCi()) updates are
// refused: the comparison fails with a message saying so, and nothing is written.
// On a failed comparison the render and an amplified difference image are written to
// build/.../test-output/goldens/ and their paths are part of the failure message.
#include "vitrine/image.h"

#include <gtest/gtest.h>
#include <filesystem>
#include <string>

namespace vitrine::test {

// Two bounds, both must hold. The outlier bound (Filament renderdiff's: at most 0.1 % of pixels beyond
// 5/255) lets a few edge pixels move; alone it misses a small global shift, because a 2 % change of
// radiance moves an sRGB-encoded mid-tone by only about 1/255. The mean bound catches that: renders on
// lavapipe are deterministic (byte-identical run to run), so a tenth of a code value on average is a real
// change, even where most of the frame is background.
struct ImageTolerance {
    int maxChannelDiff = 5;           // in 1/255 units (for 16-bit images, compared at 8-bit scale)
    double maxFractionOver = 0.001;   // fraction of pixels allowed beyond maxChannelDiff (0.1 %)
    double maxMeanDiff = 0.1;         // mean absolute channel difference, 1/255 units
};

struct ImageDiff {
    int maxDiff = 0;          // largest channel difference, 1/255 units
    double fractionOver = 0;  // fraction of pixels with any channel beyond the tolerance
    double meanDiff = 0;      // mean absolute channel difference, 1/255 units
    double psnr = 0;          // dB over RGB(A), 8-bit scale; infinity for identical images
    bool sizeMismatch = false;
};

enum class GoldenUpdate { Off, Write, RefusedUnderCi };
// What VITRINE_UPDATE_GOLDENS=1 asks for in this environment.
GoldenUpdate goldenUpdateMode();
// The failure message of a golden update refused under CI, naming `what` (a golden or another file the
// update would rewrite).
::testing::AssertionResult goldenUpdateRefused(const std::string& what);
// Prints "golden written: PATH (...)" on stdout; `change` says how it differs from the file it replaced.
void reportGoldenWritten(const std::filesystem::path& path, const std::string& change);

ImageDiff compareImages(const ImageData& a, const ImageData& b, int channelTolerance);

::testing::AssertionResult matchesGolden(const std::string& name, const ImageData& image,
                                         const ImageTolerance& tolerance = {});

} // namespace vitrine::test
