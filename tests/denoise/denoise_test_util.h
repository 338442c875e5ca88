#pragma once
// Shared helpers for the denoise tests: skimage test images, fixed-seed noise, PSNR.
#include "vitrine/image.h"

#include <array>
#include <filesystem>
#include <string>

namespace vitrine::test::denoise {

// Paths: the test-support environment variables when set, else the ones compiled in (CMakeLists.txt).
std::filesystem::path sharedData();
std::filesystem::path vitrineBin();
std::filesystem::path scratch(const std::string& name); // a fresh, empty folder

// Debian python3-skimage's sample images (scripts/setup.sh installs the package); a missing one is a
// test failure naming the file and the package (test::requireFile).
std::filesystem::path skimageImage(const std::string& name);

// A crop of an image as F32 in [0,1], `channels` 1 (first channel) or 3.
ImageData cropFloat(const ImageData& in, int x0, int y0, int w, int h, int channels);

// Adds N(0, sigma/255) to every sample with std::mt19937(seed); values are not clipped.
ImageData addGaussianNoise(const ImageData& clean, double sigma8, unsigned seed);

// PSNR in dB on the 8-bit scale, both images clipped to [0,1] first.
double psnrDb(const ImageData& a, const ImageData& b);

} // namespace vitrine::test::denoise

namespace vitrine::test::denoise {

// A synthetic ColorChecker Classic: 6 x 4 flat patches of `patch` px on a `pitch` grid over a dark
// grey surround, the 24 BabelColor references (data/colour) as sRGB-encoded values, optionally a
// slow horizontal illumination gradient (fraction of the value across the image) and an exposure
// gain on the encoded values. F32, [0,1]. Corner patch centres: centre(0), centre(5), centre(23), centre(18).
struct SyntheticChart {
    ImageData clean;
    int pitch = 0, patch = 0, margin = 0;
    std::array<std::array<double, 3>, 24> lab{}; // CIELAB D50 references, row-major A1..F4
    // Centre of patch i (row-major) in pixels.
    std::array<double, 2> centre(int i) const {
        return {margin + (i % 6) * pitch + (patch - 1) / 2.0, margin + (i / 6) * pitch + (patch - 1) / 2.0};
    }
};
SyntheticChart makeChart(int pitch, int patch, double gradient = 0.0, double gain = 1.0);

} // namespace vitrine::test::denoise
