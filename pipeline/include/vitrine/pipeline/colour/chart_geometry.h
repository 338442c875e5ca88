#pragma once
// Where the 24 ColorChecker patches are in an image, and a robust colour for each (issue 8, "Finding
// the chart"). The chart is described by the pixel centres of its four corner patches, in the order
// dark skin, bluish green, black, white: with that order the chart's orientation (and a mirror image)
// is unambiguous. A plane-to-plane homography (Hartley & Zisserman 2004, §4.1, the 4-point DLT) maps
// chart coordinates (u = column 0..5, v = row 0..3, patch centres at integers) to image pixels.
#include "vitrine/pipeline/colour/camera_image.h"
#include "vitrine/pipeline/colour/reference.h"

#include <array>

namespace vitrine::pipeline::colour {

struct Point2 {
    double x = 0, y = 0; // pixels; x to the right, y down, (0,0) the top-left corner of the first pixel
};

// Centres of the patches dark skin (0), bluish green (5), black (23), white (18), in that order.
using ChartCorners = std::array<Point2, 4>;

class Homography {
public:
    std::array<double, 9> m{1, 0, 0, 0, 1, 0, 0, 0, 1}; // row-major 3x3, chart (u,v,1) -> image
    Point2 apply(Point2 p) const;
    Homography inverse() const;
};

// The chart-to-image homography. Errors: non-finite corners, corners outside the image, a
// quadrilateral that is not convex (a wrong corner order), or one too small for the patches to be
// sampled (each sample area must cover at least minPatchPixels pixels).
Result<Homography> chartHomography(const ChartCorners& corners, int width, int height, int minPatchPixels = 16,
                                   double sampleHalfSize = 0.2);

// The pixel centre of each patch, X-Rite order.
std::array<Point2, kPatchCount> patchCentres(const Homography& chartToImage);

struct SamplingSettings {
    double halfSize = 0.2;        // half side of the sampled square, in patch pitches (a patch is ~0.85 pitch)
    double trim = 0.15;           // fraction of pixels dropped at each end (by brightness) before averaging
    double saturationLevel = 0.98; // linear value at or above which a channel counts as clipped
    double saturatedFraction = 0.02; // a patch with more clipped pixels than this is flagged saturated
    double glareSpread = 0.25;     // (p90 - p10) of brightness above this share of the (median + 10% white)
};

struct PatchSample {
    vitrine::colour::Vec3 rgb{};  // trimmed mean, camera-linear
    double spread = 0;            // (p90 - p10) / (median + 0.1 white median), brightness
    double deviation = 0;         // standard deviation of brightness (sum of channels), all pixels
    int pixels = 0;               // pixels in the sample square
    bool saturated = false;       // clipped pixels: the patch is left out of the fit
    bool glare = false;           // uneven or brighter than the white patch: left out of the fit
};

// Samples the central square of each patch: the pixels whose centres map (by the inverse homography)
// inside it; the mean of the middle (1 - 2 trim) by brightness. Errors: a patch with fewer than 4
// pixels, or one outside the image.
Result<std::array<PatchSample, kPatchCount>> samplePatches(const LinearImage& image, const Homography& chartToImage,
                                                           const SamplingSettings& settings = {});

// Checks the orientation from the colours: the bottom row must run from white to black with falling
// brightness. An error names the likely cause (corners in the wrong order, or no chart there).
Result<void> checkNeutralRow(const std::array<PatchSample, kPatchCount>& samples);

} // namespace vitrine::pipeline::colour
