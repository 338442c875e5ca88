#pragma once
// The `color calibrate` stage (issue 8): find (or take) the chart, sample the patches, fit the
// camera-to-XYZ model, score it with CIEDE2000 against the chosen reference set.
#include "vitrine/pipeline/colour/camera_image.h"
#include "vitrine/pipeline/colour/chart_geometry.h"
#include "vitrine/pipeline/colour/colour_fit.h"
#include "vitrine/pipeline/colour/reference.h"

#include <filesystem>
#include <optional>
#include <string>

namespace vitrine::pipeline::colour {

struct CalibrateSettings {
    ReferenceSet reference = ReferenceSet::XRite2014;
    std::filesystem::path referenceCsv; // empty: the built-in reference data (reference.h)
    std::optional<ChartCorners> corners; // nullopt: detect the chart (chart_detect.h)
    InputSettings input;
    SamplingSettings sampling;
    FitSettings fit;
};

struct PatchReport {
    std::string name;
    Point2 centre;                          // pixels
    vitrine::colour::Vec3 camera{};         // sampled camera-linear RGB
    vitrine::colour::Vec3 referenceLab{};   // D50
    vitrine::colour::Vec3 correctedLab{};   // D50, the chosen model applied to `camera`
    double de00 = 0;                        // training ΔE00 (model fitted with this patch)
    double de00Loo = 0;                     // NaN when the patch was left out of the fit
    double deltaL = 0;                      // L* corrected - reference
    bool saturated = false, glare = false, used = true;
};

struct CalibrationReport {
    std::string reference;        // "xrite2014" | "xrite2005" | "babelcolor"
    std::string referenceSource;  // the CSV's source column
    std::string method;           // the chosen fit method
    std::string chart;            // "given corners" or "detected"
    ChartCorners corners{};
    double de00Mean = 0, de00Max = 0;       // over the patches used in the fit
    double de00LooMean = 0, de00LooMax = 0; // leave-one-out, the chosen method
    double deltaLMean = 0;                  // mean |ΔL*| over the used patches
    double exposureErrorStops = 0;          // mean log2(Y corrected / Y reference) over B4-E4 (patches 20-23)
    double inputExposureStops = 0;          // the same for the uncorrected input, read as linear sRGB
                                            // (how far the photo itself was from a correct exposure)
    std::array<PatchReport, kPatchCount> patches;
    std::vector<MethodScore> scores;        // every method tried
};

struct Calibration {
    ColourModel model;
    InputEncoding encoding = InputEncoding::Auto; // how the calibration image was decoded
    CalibrationReport report;
};

// Calibrates from an image already in camera-linear RGB. Errors: no chart (detection failed, or the
// colours at the given corners are not a ColorChecker), bad corners, too many flagged patches.
Result<Calibration> calibrateChart(const LinearImage& image, const CalibrateSettings& settings);

// Reads the file (camera_image.h) and calibrates; errors name the file.
Result<Calibration> calibrateChartFile(const std::filesystem::path& image, const CalibrateSettings& settings);

// The report as JSON with the keys reference, method, de00_mean, de00_max, de00_loo_mean,
// de00_loo_max, delta_L_mean, exposure_error_stops and patches (per-patch ΔE00 and flags).
std::string reportJson(const CalibrationReport& report);
// The same as a fixed-width table for people.
std::string reportTable(const CalibrationReport& report);

} // namespace vitrine::pipeline::colour
