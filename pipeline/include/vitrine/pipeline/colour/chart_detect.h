#pragma once
// Finds a ColorChecker Classic / Passport (24 patches) with no help (issue 8, "Finding the chart").
// OpenCV's mcc detector (contrib, 4.6) proposes chart boxes; because of its known 4.6 bugs
// (docs/platform.md: corners at (0,0), small charts mislocated, wrong N6.5/N3.5 reference colours) its
// output is only a proposal: boxes with (0,0), non-finite, outside or non-convex corners are
// rejected; each remaining box is tried in all eight corner labellings; the labelling is chosen
// from the patch colours (the bottom row must darken from white to black and a linear fit must
// explain the patches), never from the detector's own colours; the corners are then refined by a
// local search that makes the sampled patches as even as possible.
#include "vitrine/pipeline/colour/camera_image.h"
#include "vitrine/pipeline/colour/chart_geometry.h"

namespace vitrine::pipeline::colour {

struct DetectSettings {
    int maxCharts = 4;          // boxes asked from mcc (the best scoring one wins)
    double maxFitDe00 = 12.0;   // a labelling whose linear-fit mean ΔE00 exceeds this is "no chart"
    bool refine = true;         // local corner refinement after the labelling
    std::filesystem::path referenceCsv; // colours that decide the labelling; empty: the built-in data
};

struct Detection {
    ChartCorners corners;       // patch centres of dark skin, bluish green, black, white
    double fitDe00 = 0;         // mean training ΔE00 of a linear fit at these corners (the score)
};

// Errors: "no ColorChecker found" with the reason (mcc found nothing, or nothing it found passed
// the checks above).
Result<Detection> detectChartDetailed(const LinearImage& image, const DetectSettings& settings = {});
inline Result<ChartCorners> detectChart(const LinearImage& image, const DetectSettings& settings = {}) {
    auto d = detectChartDetailed(image, settings);
    if (!d) return d.error();
    return d->corners;
}

} // namespace vitrine::pipeline::colour
