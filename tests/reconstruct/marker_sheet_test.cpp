// The printable marker sheet (marker_sheet.h): assets/markers/sheet.svg is the generator's output exactly
// (VITRINE_UPDATE_GOLDENS=1 rewrites it: scripts/update-goldens.sh MarkerSheet), and its layout is what
// the notes promise: twelve distinct ids, every marker (with its one-cell white margin) on the page inside
// a 15 mm printer margin, none overlapping another's margin, and the free area left in the middle; and the
// SVG's black squares, rasterised here at 8 px/mm (its paths are axis-aligned rectangles), are found by
// the detector with the right ids at the layout's centres.
#include "testsupport.h"

#include "vitrine/pipeline/reconstruct/marker_sheet.h"
#include "vitrine/pipeline/reconstruct/markers.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

namespace vitrine::test {
namespace {

namespace rc = pipeline::reconstruct;

TEST(MarkerSheet, FileInAssetsIsTheGeneratedSheet) {
    const rc::MarkerSheet sheet = rc::defaultMarkerSheet();
    const std::string svg = rc::markerSheetSvg(sheet);
    const auto path = sourceDir() / "assets" / "markers" / "sheet.svg";
    if (const char* u = std::getenv("VITRINE_UPDATE_GOLDENS"); u && std::string(u) == "1" && !underCi()) {
        std::filesystem::create_directories(path.parent_path());
        writeText(path, svg);
    }
    EXPECT_EQ(readText(path), svg) << path << " differs from markerSheetSvg(); regenerate with scripts/update-goldens.sh MarkerSheet";
    EXPECT_TRUE(contains(svg, "--markers aruco:4X4_50:40"));
}

TEST(MarkerSheet, LayoutFitsThePageAndLeavesTheMiddleFree) {
    const rc::MarkerSheet s = rc::defaultMarkerSheet();
    ASSERT_EQ(s.markers.size(), 12u);
    std::set<int> ids;
    const double half = s.markerMm / 2 + s.markerMm / 6; // the square and its one-cell margin (4X4: 6 cells a side)
    for (const auto& m : s.markers) {
        ids.insert(m.id);
        EXPECT_GE(m.centre.x - s.markerMm / 2, 15.0);
        EXPECT_GE(m.centre.y - s.markerMm / 2, 15.0);
        EXPECT_LE(m.centre.x + s.markerMm / 2, s.widthMm - 15.0);
        EXPECT_LE(m.centre.y + s.markerMm / 2, s.heightMm - 15.0);
        EXPECT_FALSE(m.centre.x > 65 && m.centre.x < s.widthMm - 65 && m.centre.y > 75 && m.centre.y < 195) << "marker " << m.id << " in the free area";
        for (const auto& n : s.markers)
            if (n.id != m.id) {
                EXPECT_TRUE(std::abs(n.centre.x - m.centre.x) > 2 * half || std::abs(n.centre.y - m.centre.y) > 2 * half) << m.id << " " << n.id;
            }
    }
    EXPECT_EQ(ids.size(), 12u);
    EXPECT_EQ(*ids.begin(), 0);
    EXPECT_EQ(*ids.rbegin(), 11);
}

TEST(MarkerSheet, SvgRasterisedIsDetectedWithTheLayoutsIdsAndCentres) {
    const rc::MarkerSheet sheet = rc::defaultMarkerSheet();
    const std::string svg = rc::markerSheetSvg(sheet);
    constexpr double kPxPerMm = 8;
    cv::Mat page(int(sheet.heightMm * kPxPerMm), int(sheet.widthMm * kPxPerMm), CV_8U, cv::Scalar(255));
    size_t rects = 0;
    const std::string open = "<path fill=\"#000\" d=\"";
    for (size_t at = svg.find(open); at != std::string::npos; at = svg.find(open, at + 1)) {
        const size_t begin = at + open.size(), end = svg.find('"', begin);
        const std::string d = svg.substr(begin, end - begin);
        double x0, y0, x1, y1, x2;
        int used = 0;
        for (size_t p = 0; p < d.size(); p += size_t(used)) {
            ASSERT_EQ(std::sscanf(d.c_str() + p, "M%lf %lfH%lfV%lfH%lfz%n", &x0, &y0, &x1, &y1, &x2, &used), 5) << d.substr(p, 40);
            ASSERT_EQ(x2, x0);
            cv::rectangle(page, cv::Point(int(std::lround(x0 * kPxPerMm)), int(std::lround(y0 * kPxPerMm))),
                          cv::Point(int(std::lround(x1 * kPxPerMm)) - 1, int(std::lround(y1 * kPxPerMm)) - 1), cv::Scalar(0), cv::FILLED);
            ++rects;
        }
    }
    ASSERT_GT(rects, 12u);
    const auto png = scratchDir("marker_sheet") / "sheet.png";
    cv::imwrite(png.string(), page);
    auto dict = rc::arucoDictionary(sheet.dictionary);
    ASSERT_TRUE(dict.ok());
    auto found = rc::detectArucoMarkers(png, *dict);
    ASSERT_TRUE(found.ok()) << found.message();
    EXPECT_EQ(found->size(), sheet.markers.size());
    for (const auto& m : sheet.markers) {
        const rc::DetectedMarker* d = nullptr;
        for (const auto& f : *found)
            if (f.id == m.id) d = &f;
        ASSERT_NE(d, nullptr) << "marker " << m.id << " not found in " << png;
        glm::dvec2 c(0.0);
        for (const auto& k : d->corners) c += k / (4.0 * kPxPerMm);
        EXPECT_LT(glm::length(c - m.centre), 0.2) << "marker " << m.id;
        // Printed upright: corner 0 (top-left) to corner 1 (top-right) runs along +x of the page.
        EXPECT_NEAR(d->corners[1].x - d->corners[0].x, sheet.markerMm * kPxPerMm, 2.0) << "marker " << m.id;
        EXPECT_NEAR(d->corners[1].y - d->corners[0].y, 0.0, 2.0) << "marker " << m.id;
    }
}

} // namespace
} // namespace vitrine::test
