// report.html in a real browser (issue 17 part 1): Debian's headless Chromium opens the page at a desktop
// and at a phone's width (390 CSS px, an iPhone 12-15's): every picture loads and nothing runs off the
// page sideways. Two control pages show that the check sees a broken image and an overflow.
#include "browser_check.h"
#include "testsupport.h"

#include "vitrine/pipeline/report/report_html.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace vitrine::test {
namespace {

namespace fs = std::filesystem;

TEST(ReportHtmlBrowser, readsAtDesktopAndPhoneWidthsWithEveryPictureAndNoSidewaysScroll) {
    const fs::path dir = scratchDir("report_browser");
    fs::create_directories(dir / "pictures");
    fs::create_directories(dir / "derived");
    for (const char* p : {"master.png", "low.png", "low_deviation.png"}) fs::copy_file(sourceDir() / "tests/goldens/bunny_default.png", dir / "pictures" / p);
    writeText(dir / "derived/low.glb", std::string(1500, 'x'));
    writeText(dir / "master.ply", std::string(4000, 'x'));
    // A report as wide as a real one: a long unbroken path, long lists, a wide table of levels.
    writeText(dir / "report.json", R"({"source": "/museum/collection/2026/inventory-number-1927-0042-bust-of-a-woman-in-marble/scan_highres_final_v3.ply",
      "classification": {"diagonal_mm": 250.0, "bbox_size_mm": [161.04, 120.4, 148.2]}, "master": {"faces": 340585},
      "distance": {"bound_mm": 0.05, "bound_met": true, "input_to_master": {"max_mm": 0.0412}, "master_to_input": {"max_mm": 0.0398}},
      "derived": {"lods": [{"name": "mid", "triangles": 200000, "deviation": {"mean_mm": 0.0001, "stddev_mm": 0.0009, "rms_mm": 0.0009,
                  "hausdorff_mm": 0.0113, "within_one_sigma_percent": 77.98}},
                 {"name": "low", "triangles": 2000, "deviation": {"mean_mm": -0.0123, "stddev_mm": 0.2, "rms_mm": 0.603261,
                  "hausdorff_mm": 3.14159, "within_one_sigma_percent": 75.9433}}]},
      "bake": {"lods": [{"name": "low", "atlas": {"texture_size": 512, "charts": 12, "fill_rate": 0.7712, "texel_size_mm": 0.4321},
               "bake": {"misses": 0, "ambiguous": 3}}]},
      "evidence": {"comparisons": [{"model": "low without maps", "image": "pictures/low_nomaps_and_a_long_name_for_the_picture.png", "psnr_db": 20.221,
                   "mean_delta_e00": 11.04, "pixels": 128270}]},
      "samples": [1.123456, 2.123456, 3.123456, 4.123456, 5.123456, 6.123456, 7.123456, 8.123456, 9.123456, 10.123456, 11.123456, 12.123456,
                  13.123456, 14.123456, 15.123456, 16.123456, 17.123456],
      "process": {"checks_passed": true, "failed_checks": []}})");
    auto page = pipeline::report::writeReportHtml(dir, {{"pictures/master.png", "the master", "Master"},
                                                        {"pictures/low.png", "the low level", "Derived"},
                                                        {"pictures/low_deviation.png", "its deviation", "Derived", 0.06}});
    ASSERT_TRUE(page) << page.message();
    for (const auto& [w, h] : {std::pair{1280, 900}, std::pair{390, 844}}) {
        SCOPED_TRACE(std::to_string(w) + " px");
        const PageCheck c = checkPageInChromium(*page, w, h);
        ASSERT_TRUE(c.ran) << c.message;
        EXPECT_EQ(c.viewportWidth, w);
        EXPECT_EQ(c.images, 3);
        EXPECT_EQ(c.brokenImages, 0) << c.broken;
        EXPECT_EQ(c.overflowPx, 0);
    }

    // The controls: a missing picture and a page wider than the phone.
    writeText(dir / "controls.html", "<!DOCTYPE html><html><head><meta name=\"viewport\" content=\"width=device-width\"></head><body>"
                                     "<img src=\"pictures/missing.png\"><div style=\"width:2000px\">wide</div></body></html>");
    const PageCheck bad = checkPageInChromium(dir / "controls.html", 390, 844);
    ASSERT_TRUE(bad.ran) << bad.message;
    EXPECT_EQ(bad.brokenImages, 1);
    EXPECT_EQ(bad.broken, "pictures/missing.png");
    EXPECT_GT(bad.overflowPx, 1000);
}

} // namespace
} // namespace vitrine::test
