#pragma once
// The denoise stage's output file: a TIFF of the image as it is (U16 for the denoiser's integer
// output), written atomically (vitrine::writeAtomically). Written here rather than through
// vitrine::writeImage, which (importer/image.cpp as of this commit) asks OpenImageIO for a writer by
// the bare extension (".tif"), which it does not recognise.
#include "vitrine/image.h"
#include "vitrine/result.h"

#include <filesystem>

namespace vitrine::pipeline::denoise {

// Errors name the file: an empty or inconsistent image, an unwritable folder, an OIIO failure.
Result<void> writeTiff(const std::filesystem::path& path, const ImageData& image);

} // namespace vitrine::pipeline::denoise
