#pragma once
// Synthetic photographs of a ColorChecker Classic, made by the tests themselves (issue 8, "Quality").
// Reference Lab (D50) -> linear sRGB (Bradford) -> a camera model with every defect the issue lists:
// channel mixing, a white-balance error (colour cast), exposure, a saturation boost like rendering
// sRGB content as Display P3, a tone curve, vignetting, perspective, sensor noise and quantisation.
// The geometry is an explicit chart-to-image homography built here, independent of the library's.
#include "vitrine/colour.h"
#include "vitrine/image.h"

#include <array>
#include <cstdint>

namespace vitrine::test {

using Mat3 = std::array<double, 9>; // row-major

struct SyntheticCamera {
    Mat3 mixing{0.70, 0.25, 0.05, 0.12, 0.76, 0.12, 0.04, 0.22, 0.74}; // camera RGB from scene linear sRGB
    colour::Vec3 whiteBalanceError{1.18, 1.0, 0.78};                   // a warm cast
    double exposure = 0.85;       // scene white (Y = 1) lands at this camera value
    bool p3Boost = true;          // camera values interpreted as Display P3 and converted to sRGB
    double toneExponent = 0.92;   // v -> v^e before the sRGB encoding (a phone's lift of the mid-tones)
    double encodedSaturation = 1.0; // chroma gain applied to the encoded values (a non-linear boost)
    double noise = 0.006;         // Gaussian, in encoded units (0.006 = 1.5 codes at 8 bits)
    double vignetting = 0.25;     // irradiance 1 - k r^2, r = 1 at the frame corners
    bool sixteenBit = false;      // 16-bit output instead of 8-bit
    std::uint32_t seed = 1;
};

struct SyntheticScene {
    int width = 256, height = 256;
    Mat3 chartToImage{};          // chart (u = column, v = row; patch centres at integers) -> pixels
    colour::Vec3 background{0.18, 0.18, 0.18}; // linear sRGB of the backdrop
    int glarePatch = -1;          // a patch with a specular highlight on part of it (-1: none)
};

// A chart centred at (cx, cy) px with the given pitch (px per patch), rotation (degrees) and a
// perspective tilt (px, py in 1/chart-unit; 0 = frontal).
Mat3 chartPlacement(double cx, double cy, double pitch, double rotationDeg, double px = 0, double py = 0);

// Image position of chart coordinates (u, v).
std::array<double, 2> project(const Mat3& h, double u, double v);

// Renders the photograph: 3-channel U8 (or U16) encoded values as the camera would write them.
// labD50: the 24 reference patches (X-Rite order).
ImageData renderChartPhoto(const std::array<colour::Vec3, 24>& labD50, const SyntheticCamera& camera,
                           const SyntheticScene& scene);

// The patch-centre corners (dark skin, bluish green, black, white) as "x0,y0,...,x3,y3".
std::string cornersArgument(const Mat3& chartToImage);

} // namespace vitrine::test
