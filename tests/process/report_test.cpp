// The report pieces: foreground image comparison (PSNR, CIEDE2000) and report.html.
#include "vitrine/pipeline/report/image_metrics.h"
#include "vitrine/pipeline/report/report_html.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vitrine::pipeline::report {
namespace {

ImageData filled(int w, int h, float r, float g, float b) {
    ImageData im(w, h, 3, PixelType::U8);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) im.set(x, y, 0, r), im.set(x, y, 1, g), im.set(x, y, 2, b);
    return im;
}

void square(ImageData& im, int x0, int y0, int n, float v) {
    for (int y = y0; y < y0 + n; ++y)
        for (int x = x0; x < x0 + n; ++x)
            for (int c = 0; c < 3; ++c) im.set(x, y, c, v);
}

TEST(CompareForeground, countsOnlyObjectPixelsAndGivesTheExactPsnr) {
    ImageData a = filled(64, 64, 0.5f, 0.5f, 0.5f), b = a;
    square(a, 10, 10, 20, 200.0f / 255.0f); // 400 object pixels
    square(b, 10, 10, 20, 190.0f / 255.0f);
    auto r = compareForeground(a, b);
    ASSERT_TRUE(r) << r.message();
    EXPECT_EQ(r->pixels, 400u);
    // Every compared sample differs by 10/255: PSNR = 20 log10(255/10).
    EXPECT_NEAR(r->psnrDb, 20.0 * std::log10(25.5), 1e-5); // samples are float: 1e-5 dB covers their rounding
    EXPECT_GT(r->meanDeltaE00, 1.0);
    EXPECT_NEAR(r->meanDeltaE00, r->p95DeltaE00, 1e-9);

    // A model pixel missing in one image still counts (the union of both silhouettes).
    square(b, 40, 40, 5, 1.0f);
    auto u = compareForeground(a, b);
    ASSERT_TRUE(u);
    EXPECT_EQ(u->pixels, 425u);
    EXPECT_LT(u->psnrDb, r->psnrDb);

    auto same = compareForeground(a, a);
    ASSERT_TRUE(same);
    EXPECT_TRUE(std::isinf(same->psnrDb));
    EXPECT_EQ(same->meanDeltaE00, 0.0);
}

TEST(CompareForeground, rejectsMismatchedOrEmptyImages) {
    const ImageData a = filled(8, 8, 0.2f, 0.2f, 0.2f);
    EXPECT_FALSE(compareForeground(a, filled(8, 9, 0.2f, 0.2f, 0.2f)));
    EXPECT_FALSE(compareForeground(a, a)); // background only
    EXPECT_FALSE(compareForeground(ImageData(8, 8, 1, PixelType::U8), ImageData(8, 8, 1, PixelType::U8)));
}

TEST(ReportHtml, summarisesEscapesAndListsEveryField) {
    const std::string json = R"({"source": "a<b>.ply", "classification": {"diagonal_mm": 200.0},
      "derived": {"lods": [{"name": "low", "triangles": 700, "deviation": {"mean_mm": 0.01, "stddev_mm": 0.2, "rms_mm": 0.21,
                  "hausdorff_mm": 1.0, "within_one_sigma_percent": 70.5}}]}, "odd": [1, 2, 3]})";
    auto html = reportHtml(json, {{"pictures/x.png", "the <x>", "Master"}});
    ASSERT_TRUE(html) << html.message();
    EXPECT_NE(html->find("a&lt;b&gt;.ply"), std::string::npos);
    EXPECT_EQ(html->find("a<b>"), std::string::npos);
    EXPECT_NE(html->find("1 mm (0.5 %)"), std::string::npos) << *html; // Hausdorff as mm and % of the diagonal
    EXPECT_NE(html->find("<img src=\"pictures/x.png\""), std::string::npos);
    EXPECT_NE(html->find("the &lt;x&gt;"), std::string::npos);
    EXPECT_NE(html->find("[1, 2, 3]"), std::string::npos);
    EXPECT_FALSE(reportHtml("[1, 2]", {}));
    EXPECT_FALSE(reportHtml("{not json", {}));
}

} // namespace
} // namespace vitrine::pipeline::report
