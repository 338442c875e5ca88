#pragma once
// The overlay picture of a calibration (issue 8): the photo (sRGB-encoded, exposed so the white patch
// sits near 90 %), the outline of every sampled square and its patch number 1-24. Green outlines:
// patches used in the fit; red: saturated or glare, left out.
#include "vitrine/pipeline/colour/calibrate.h"

#include <filesystem>

namespace vitrine::pipeline::colour {

// Writes an 8-bit PNG (any extension OIIO writes works), atomically.
Result<void> writeChartOverlay(const std::filesystem::path& path, const LinearImage& image,
                               const CalibrationReport& report, double sampleHalfSize = 0.2);

} // namespace vitrine::pipeline::colour
