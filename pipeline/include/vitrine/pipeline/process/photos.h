#pragma once
// The photographs before the reconstruction, the first stage of `vitrine process PHOTOS...` (process.h):
// the ColorChecker shot, the calibration, the noise, CBM3D where it calls for it, and every photo corrected.
#include "vitrine/pipeline/process/process.h"
#include "vitrine/pipeline/report/report_html.h"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace vitrine::pipeline::process {

struct PreparedPhotos {
    std::vector<std::filesystem::path> corrected; // dir/photos/NAME.tif: the reconstruction's input
    std::vector<std::filesystem::path> sources;   // the photos they were made from (same order)
    bool calibrated = false;
    bool denoised = false;
    double sigmaMedian = 0;                       // the noise estimate's median over the views, 8-bit codes
    std::vector<std::filesystem::path> chartPhotos; // the photos in which a chart was found (or the --chart one among them)
    std::vector<std::pair<std::string, std::string>> sections; // report.json's "colour" and "noise" (JSON)
    std::vector<report::Picture> pictures;        // the chart overlay, dir/pictures/chart.png
    std::vector<std::string> lines;
};

// The ColorChecker shot (settings.chart, or found among the photos by chart detection: the best fitting
// detection), the calibration, the noise measured and CBM3D where it calls for it (PhotoSettings::denoise),
// every photo corrected into dir/photos/ (8-bit sRGB TIFF, its camera metadata kept). A photo in which the
// chart was found is the calibration's, not a view of the artefact, and takes no part in the reconstruction,
// unless the chart is in more than half of the photos (a chart that stands in the scene). Errors name the
// file: a --chart image without a chart, an unreadable photo, two photos of the same name, no view left.
// No chart: `calibrated` is false, the photos are written uncorrected and Callbacks::warn says so.
Result<PreparedPhotos> preparePhotos(const std::vector<std::filesystem::path>& photos, const std::filesystem::path& dir,
                                     const PhotoSettings& settings, const Callbacks& callbacks = {});

} // namespace vitrine::pipeline::process
