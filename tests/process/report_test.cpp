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
    EXPECT_NE(html->find("1.00 mm (0.50 %)"), std::string::npos) << *html; // Hausdorff as mm and % of the diagonal
    EXPECT_NE(html->find("<img src=\"pictures/x.png\""), std::string::npos);
    EXPECT_NE(html->find("the &lt;x&gt;"), std::string::npos);
    EXPECT_NE(html->find("[1, 2, 3]"), std::string::npos);
    EXPECT_FALSE(reportHtml("[1, 2]", {}));
    EXPECT_FALSE(reportHtml("{not json", {}));
}

// Issue 17: a curator reads the verdict first (what was made, whether every check passed, what to
// publish, the files and their sizes), figures rounded to what they mean, every term explained, at a
// phone's width.
TEST(ReportHtml, opensWithAVerdictTheFilesAndRoundedExplainedFigures) {
    const std::string json = R"({"source": "bust.ply", "classification": {"diagonal_mm": 250.0, "bbox_size_mm": [161.04, 120.4, 148.2]},
      "master": {"faces": 340585}, "distance": {"bound_mm": 0.05, "bound_met": true},
      "derived": {"lods": [{"name": "low", "triangles": 2000, "deviation": {"mean_mm": -0.0123, "stddev_mm": 0.2, "rms_mm": 0.603261,
                  "hausdorff_mm": 3.14159, "within_one_sigma_percent": 75.9433}}]},
      "bake": {"lods": [{"name": "low", "atlas": {"texture_size": 512, "charts": 12, "fill_rate": 0.7712, "texel_size_mm": 0.4321}, "bake": {"misses": 0, "ambiguous": 3}}]},
      "process": {"checks_passed": false, "failed_checks": ["maps: the low level's maps make it 2.0 dB worse"]}})";
    const std::vector<ReportFile> files = {{"derived/low.glb", 1400000}, {"derived/mid.glb", 5300000}, {"master.glb", 12000000}, {"master.ply", 9000000},
                                           {"textures/low_diffuse.ktx2", 2200}};
    auto html = reportHtml(json, {}, files);
    ASSERT_TRUE(html) << html.message();
    const std::string& h = *html;
    auto has = [&](const std::string& s) { return h.find(s) != std::string::npos; };
    EXPECT_LT(h.find("At a glance"), h.find("<h2>Summary</h2>")); // the verdict comes first
    EXPECT_TRUE(has("1 check failed")) << h;
    EXPECT_TRUE(has("the low level&#39;s maps") || has("the low level's maps")) << h;
    EXPECT_FALSE(has("Every check passed"));
    EXPECT_TRUE(has("340585 triangles, 161 × 120 × 148 mm")) << h;
    EXPECT_TRUE(has("within 0.05 mm of the scan")) << h;
    EXPECT_TRUE(has("typically 0.60 mm from the master")) << h; // 0.603261 rounded
    EXPECT_TRUE(has("76 %")) << h;                                // 75.9433 %
    EXPECT_FALSE(has("0.603261 mm")) << h;
    EXPECT_TRUE(has("77 %")) << h;        // the fill rate, 0.7712
    EXPECT_TRUE(has("0.43 mm")) << h;     // the texel
    EXPECT_TRUE(has("For the museum's website:</b> <a href=\"derived/low.glb\">derived/low.glb</a> (1.4 MB)")) << h;
    EXPECT_TRUE(has("<a href=\"derived/mid.glb\">derived/mid.glb</a> (5.3 MB)")) << h;
    EXPECT_TRUE(has("The package's files: 5, 28 MB in all")) << h;
    EXPECT_TRUE(has("2.2 kB")) << h;
    EXPECT_TRUE(has("<abbr title=\"root mean square distance")) << h;
    EXPECT_TRUE(has("<dt>Hausdorff</dt>")) << h; // the list of terms
    EXPECT_TRUE(has("name=\"viewport\" content=\"width=device-width")) << h;
    EXPECT_TRUE(has("@media print")) << h;
    EXPECT_TRUE(has("class=\"scroll\"")) << h; // wide tables scroll inside their box at 390 px

    // A deviation picture gets its colour bar in mm: the maps' blue-white-red, end to end.
    auto withBar = reportHtml(json, {{"pictures/low_deviation.png", "low: deviation", "Derived", 0.06}, {"pictures/low.png", "low", "Derived"}});
    ASSERT_TRUE(withBar);
    EXPECT_NE(withBar->find("linear-gradient(to right,#0000ff,"), std::string::npos) << *withBar;
    EXPECT_NE(withBar->find(",#ffffff,"), std::string::npos);
    EXPECT_NE(withBar->find(",#ff0000)"), std::string::npos);
    EXPECT_NE(withBar->find("<span>−0.06 mm</span><span>0</span><span>+0.06 mm</span>"), std::string::npos) << *withBar;
    size_t bars = 0;
    for (size_t at = withBar->find("class=\"bar\""); at != std::string::npos; at = withBar->find("class=\"bar\"", at + 1)) ++bars;
    EXPECT_EQ(bars, 1u); // the plain picture has none

    // Every check passed, and no process section: the master's bound decides.
    auto ok = reportHtml(R"({"source": "s.ply", "distance": {"bound_met": true}})", {});
    ASSERT_TRUE(ok);
    EXPECT_NE(ok->find("Every check passed"), std::string::npos);
    auto bad = reportHtml(R"({"source": "s.ply", "distance": {"bound_met": false}})", {});
    ASSERT_TRUE(bad);
    EXPECT_NE(bad->find("further from the scan than its bound"), std::string::npos);
}

} // namespace
} // namespace vitrine::pipeline::report
