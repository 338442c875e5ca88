#pragma once
// Noise measurement (issue 9, "Noise measurement"): with a ColorChecker chart, the seed's Eq. 3
// (RMS noise on the six grey patches, slow variations removed, normalised to white - black) and
// Eq. 6 (SNR_BW); without a chart, Immerkaer's estimate from the image alone.
//   [1] Immerkaer 1996, "Fast Noise Variance Estimation", CVIU 64(2):300-302.
#include "vitrine/image.h"
#include "vitrine/result.h"

#include <array>
#include <string>
#include <vector>

namespace vitrine::pipeline::denoise {

// Chart-free estimate of additive Gaussian noise sigma, in 8-bit units (0..255 scale; F32 images on
// the [0,1] scale), by [1] Eq. 3: sigma = sqrt(pi/2) / (6 (W-2)(H-2)) * sum |I * N|, N the 3x3
// difference-of-Laplacians mask. Per channel, then the root mean square over the colour channels
// (alpha ignored). Image structure inflates it slightly (edges), so a textured image reads high.
// Errors: empty, smaller than 3x3, NaN/Inf samples.
Result<double> estimateNoiseSigma(const ImageData& image);
// The same for one channel.
Result<double> estimateNoiseSigmaChannel(const ImageData& image, int channel);

// The four outer corners of a ColorChecker Classic in image pixels, centres of the corner patches:
// dark skin (A1, top left), bluish green (F1, top right), black (F4, bottom right) and white (A4,
// bottom left), the order the chart's printed layout gives when it is upright.
struct ChartCorners {
    std::array<double, 2> darkSkin, bluishGreen, black, white;
};

struct NoiseSettings {
    double patchFraction = 0.5; // side of the sampled square, as a fraction of the patch pitch
};

struct PatchNoise {
    std::string name;                 // "white", "neutral 8", ..., "black"
    std::array<double, 4> mean{};     // R, G, B, Y in 8-bit units (Y = Rec.709 luma of the samples)
    std::array<double, 4> rms{};      // residual RMS after removing a fitted plane, 8-bit units
    std::array<double, 4> snrDb{};    // 20 log10(mean / rms)
    std::array<double, 4> noisePercent{}; // seed Eq. 3: 100 * rms / (S_white - S_black)
};

struct NoiseReport {
    bool chart = false;                // true when corners were given
    std::vector<PatchNoise> greyPatches; // six, white to black (A4..F4)
    std::array<double, 4> snrBwDb{};   // seed Eq. 6: 20 log10((S_white - S_black) / N_mid), N_mid = RMS
                                       // of the middle grey patches (neutral 6.5 and 5)
    std::array<double, 4> noisePercent{}; // mean of Eq. 3 over the six grey patches
    double sigmaEstimate = 0;          // chart-free estimate, 8-bit units
};

// Measures noise. Without corners only sigmaEstimate is filled. Errors: corners outside the image,
// patches too small to fit a plane (under 4x4 samples), white not brighter than black.
Result<NoiseReport> measureNoise(const ImageData& image, const ChartCorners* corners,
                                 const NoiseSettings& settings = {});

// The 24 patch centres (row-major, A1..F4 as the chart reads upright: row 0 = dark skin..bluish
// green, row 3 = white..black) from the four corner centres, by the homography they define.
Result<std::array<std::array<double, 2>, 24>> chartPatchCentres(const ChartCorners& corners);

// The report as JSON (keys noise_percent, snr_db, snr_bw_db, sigma_estimate).
std::string noiseReportJson(const NoiseReport& report);

} // namespace vitrine::pipeline::denoise
