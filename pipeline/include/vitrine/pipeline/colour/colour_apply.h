#pragma once
// The `color apply` stage (issue 8, "Application"): one profile corrects a whole photo set with the
// same correction for every frame. Output is a 16-bit TIFF in sRGB (IEC 61966-2-1 encoding) with an
// sRGB ICC profile embedded (made by lcms2), or, with `linear`, linear-light sRGB primaries with a
// matching gamma-1.0 ICC profile.
#include "vitrine/pipeline/colour/colour_profile.h"
#include "vitrine/pipeline/progress.h"

#include <filesystem>
#include <vector>

namespace vitrine::pipeline::colour {

struct ApplySettings {
    bool linearOutput = false;               // linear sRGB primaries instead of the sRGB curve
    std::optional<InputEncoding> encoding;   // override the profile's input encoding
    ProgressFn progress;                     // optional; called from worker threads
};

// Camera-linear -> linear sRGB (D65), parallel over rows. Values are not clipped.
LinearImage applyModel(const LinearImage& camera, const ColourModel& model);

// Writes linear sRGB as a 16-bit TIFF (sRGB-encoded unless `linear`), ICC profile embedded, atomically.
Result<void> writeCorrectedTiff(const std::filesystem::path& path, const LinearImage& linearSrgb, bool linear);

// Corrects every image into outDir/<stem>.tif, parallel over images (and rows within each).
// Refuses two inputs with the same stem (they would overwrite each other). On the first error
// nothing more is started and the error names the file; outputs already written stay.
Result<std::vector<std::filesystem::path>> applyProfile(const ColourProfile& profile,
                                                        const std::vector<std::filesystem::path>& images,
                                                        const std::filesystem::path& outDir,
                                                        const ApplySettings& settings = {});

} // namespace vitrine::pipeline::colour
