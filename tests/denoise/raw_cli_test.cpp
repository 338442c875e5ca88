// RAW -> denoise -> colour correction: `vitrine denoise` develops a DNG linearly (as `vitrine color`
// does) and denoises it; the result keeps the linear camera values.
#include "dng.h"
#include "testsupport.h"

#include "vitrine/image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace vitrine;

TEST(DenoiseCli, developsRawLinearlyAndReducesItsNoise) {
    const auto dir = test::scratchDir("denoise_raw");
    // Flat linear patches (0.1, 0.3, 0.6 of white) with Gaussian noise of sigma 0.02 (5.1 in 8-bit units).
    const int w = 96, h = 64;
    std::vector<float> clean(size_t(w) * h * 3), noisy(clean.size());
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0.0f, 0.02f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                const size_t i = (size_t(y) * w + x) * 3 + c;
                clean[i] = x < 32 ? 0.1f : x < 64 ? 0.3f : 0.6f;
                noisy[i] = clean[i] + noise(rng);
            }
    ASSERT_TRUE(test::writeLinearDng(dir / "shot.dng", w, h, noisy));
    std::string out;
    ASSERT_EQ(test::runCommand(test::vitrineBinary().string() + " denoise " + (dir / "shot.dng").string() + " --out " +
                                   (dir / "out").string(), &out), 0) << out;
    EXPECT_NE(out.find("--encoding linear"), std::string::npos) << out;
    auto img = readImage(dir / "out" / "shot.tif");
    ASSERT_TRUE(img.ok()) << img.message();
    ASSERT_EQ(img->width, w);
    // Away from the patch edges: the mean stays linear (within 1 % of white), the noise drops 3x or more.
    for (int p = 0; p < 3; ++p) {
        double sum = 0, sum2 = 0, sumIn = 0, sumIn2 = 0;
        int n = 0;
        for (int y = 8; y < h - 8; ++y)
            for (int x = 32 * p + 8; x < 32 * p + 24; ++x) {
                const double v = img->get(x, y, 1), u = noisy[(size_t(y) * w + x) * 3 + 1];
                sum += v, sum2 += v * v, sumIn += u, sumIn2 += u * u, ++n;
            }
        const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
        const double sdIn = std::sqrt(sumIn2 / n - (sumIn / n) * (sumIn / n));
        EXPECT_NEAR(mean, clean[size_t(32 * p + 16) * 3], 0.01) << "patch " << p;
        EXPECT_LT(sd, sdIn / 3.0) << "patch " << p << ": sigma " << sd << " from " << sdIn;
    }
}
