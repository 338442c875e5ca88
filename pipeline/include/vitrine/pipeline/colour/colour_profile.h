#pragma once
// The colour profile file written by `color calibrate` and read by `color apply`: the fitted model,
// the encoding the calibration image was decoded with, the reference set, and the calibration report.
#include "vitrine/pipeline/colour/calibrate.h"

#include <filesystem>

namespace vitrine::pipeline::colour {

struct ColourProfile {
    ColourModel model;
    InputEncoding encoding = InputEncoding::Auto; // how to decode the photos (same as the chart photo)
    std::string reference;                        // the reference set the model was fitted to
};

// JSON: {"vitrine_colour_profile": 1, "method", "gains", "matrix", "input_encoding", "reference",
// "report": {...reportJson...}}. Written atomically.
Result<void> saveProfile(const std::filesystem::path& path, const Calibration& calibration);

// Errors name the file: unreadable, not JSON, wrong version, unknown method, a matrix of the wrong
// size, non-finite numbers.
Result<ColourProfile> loadProfile(const std::filesystem::path& path);

} // namespace vitrine::pipeline::colour
