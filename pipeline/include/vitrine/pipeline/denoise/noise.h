#pragma once
// Noise measurement (issue 9, "Noise measurement"): with a ColorChecker chart, the seed's Eq. 3
// (RMS noise on the six grey patches, slow variations removed, normalised to white - black) and
// Eq. 6 (SNR_BW); without a chart, Immerkaer's estimate from the image alone.
//   [1] Immerkaer 1996, "Fast Noise Variance Estimation", CVIU 64(2):300-302.
#include "vitrine/image.h"
#include "vitrine/pipeline/colour/chart_geometry.h"
#include "vitrine/result.h"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace vitrine::pipeline::denoise {

// Chart-free estimate of additive Gaussian noise sigma, in 8-bit units (0..255 scale; F32 images on
// the [0,1] scale), after [1] Eq. 3 (sigma = sqrt(pi/2) / (6 (W-2)(H-2)) * sum |I * N|, N the 3x3
// difference-of-Laplacians mask), made robust to edges and texture by taking the median absolute
// response instead of the mean (sigma = median |I * N| / (0.6745 * 6); the response of white noise
// has standard deviation 6 sigma). Per channel, then the root mean square over the colour channels
// (alpha ignored).
// Errors: empty, smaller than 3x3, NaN/Inf samples.
Result<double> estimateNoiseSigma(const ImageData& image);
// The same for one channel.
Result<double> estimateNoiseSigmaChannel(const ImageData& image, int channel);

// The chart is located by the colour stage's geometry (pipeline/colour/chart_geometry.h): the pixel
// centres of dark skin, bluish green, black and white, and the homography they define.
using ChartCorners = vitrine::pipeline::colour::ChartCorners;

struct NoiseSettings {
    double halfSize = 0.3; // half side of the sampled square, in patch pitches (a patch is ~0.85 pitch)
};

struct PatchNoise {
    std::string name;                 // "white", "neutral 8", ..., "black"
    std::array<double, 4> mean{};     // R, G, B, Y of the stored values, 8-bit units (Y = Rec. 709
                                      // luma weights 0.2126, 0.7152, 0.0722 applied to the samples)
    std::array<double, 4> rms{};      // residual RMS after removing a least-squares plane, 8-bit units
    int pixels = 0;                   // samples in the square
    std::array<double, 4> snrDb{};    // 20 log10(mean / rms)
    std::array<double, 4> noisePercent{}; // seed Eq. 3: 100 * rms / (S_white - S_black)
};

struct NoiseReport {
    bool chart = false;                // true when corners were given
    std::vector<PatchNoise> greyPatches; // six, white to black (A4..F4)
    std::array<double, 4> snrBwDb{};   // seed Eq. 6: 20 log10((S_white - S_black) / N_mid), N_mid = RMS
                                       // of the middle grey patches (neutral 6.5 and 5)
    std::array<double, 4> noisePercent{}; // mean of Eq. 3 over the six grey patches
    std::array<double, 4> nMid{};      // N_mid of Eq. 6, 8-bit units
    double sigmaChart = 0;             // RMS of N_mid over R, G, B: the sigma the chart shows, 8-bit units
    double sigmaEstimate = 0;          // chart-free estimate, 8-bit units
};

// Measures noise on the stored values (no linearisation: the denoiser works on them too). Without
// corners only sigmaEstimate is filled. Errors: bad corners (chartHomography's), a patch with under
// 16 samples, white not brighter than black in some channel, NaN samples.
Result<NoiseReport> measureNoise(const ImageData& image, const ChartCorners* corners,
                                 const NoiseSettings& settings = {});

// The report as JSON (keys noise_percent, snr_db, snr_bw_db, sigma_estimate; with a chart also
// n_mid, sigma_chart and patches).
std::string noiseReportJson(const NoiseReport& report);

// What `vitrine denoise --noise-report` takes from a saved report: sigma_chart and snr_bw_db.Y when
// the report had a chart, else sigma_estimate (and snrBwDb NaN). Errors name the file: unreadable,
// not JSON, keys missing or not finite.
struct SavedNoise {
    double sigma = 0;   // 8-bit units
    double snrBwDb = 0; // NaN without a chart
    bool chart = false;
};
Result<SavedNoise> readNoiseReport(const std::filesystem::path& path);

} // namespace vitrine::pipeline::denoise
