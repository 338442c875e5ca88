#pragma once
// CBM3D colour denoising (issue 9, "CBM3D"). Papers implemented:
//   [1] Dabov, Foi, Katkovnik, Egiazarian 2007, "Color image denoising via sparse 3D collaborative
//       filtering with grouping constraint in luminance-chrominance space", ICIP 2007.
//   [2] Dabov et al. 2007, "Image denoising by sparse 3-D transform-domain collaborative filtering",
//       IEEE TIP 16(8) (the grey BM3D the colour version extends).
//   [3] Lebrun 2012, "An Analysis and Implementation of the BM3D Image Denoising Method", IPOL 2:175
//       (the parameter values, §3 and its reference code's defaults).
// Pipeline order (docs/architecture.md): RAW -> denoise -> colour correction, so the input is the camera's
// (or file's) RGB as stored; noise sigma is in 8-bit units (0..255 scale) whatever the sample type.
#include "vitrine/image.h"
#include "vitrine/pipeline/progress.h"
#include "vitrine/result.h"

#include <string>

namespace vitrine::pipeline::denoise {

// Parameter profiles (docs/denoise.md). Low and Medium use the IPOL parameters for sigma < 40 (Low
// with smaller Wiener groups, for speed where the noise is weak); High uses the IPOL set for
// sigma >= 40 (12x12 DCT patches, looser matching thresholds). Auto picks one from the SNR.
enum class DenoiseProfile { Auto, Low, Medium, High };
Result<DenoiseProfile> parseDenoiseProfile(const std::string& name); // "auto" | "low" | "medium" | "high"
std::string denoiseProfileName(DenoiseProfile profile);

// The SNR a noise sigma (8-bit units) stands for: 20 log10(255 / sigma), in dB.
double snrDbForSigma(double sigma);
// Auto's choice: SNR >= 28 dB (sigma <= 10.2) -> Low; SNR > 16.1 dB (sigma < 40) -> Medium; else High.
DenoiseProfile profileForSnr(double snrDb);

// One step's parameters ([3] §3: k, N, p, n, tau_match).
struct Cbm3dStepParams {
    int patchSize = 8;       // k: side of the square patch, pixels (8 or 12)
    int maxGroup = 16;       // N: most patches in a group; a power of two <= 32
    int step = 3;            // p: distance between reference patches, pixels
    int searchRadius = 16;   // n: the search window is (2n+1)^2 positions around the reference
    float tauMatch = 2500;   // largest accepted patch distance, mean squared difference, 8-bit units
};
struct Cbm3dParams {
    Cbm3dStepParams hard;      // step 1, hard thresholding on the noisy image
    Cbm3dStepParams wiener;    // step 2, empirical Wiener filter guided by the basic estimate
    float lambda3d = 2.7f;     // hard threshold, in units of the channel's sigma ([2] §6)
    float kaiserBeta = 2.0f;   // aggregation window ([2] §4.2)
    bool waveletStep1 = true;  // step 1's 2D transform: bior1.5 ([2] §6, [3] §3) for 8x8 patches, else DCT
};
// The parameters for a profile (not Auto), sigma (8-bit units) and channel count (1 or 3).
Cbm3dParams cbm3dParams(DenoiseProfile profile, double sigma, int colourChannels);

struct DenoiseSettings {
    double sigma = -1;          // noise sigma, 8-bit units; < 0: estimate it from the image (noise.h)
    DenoiseProfile profile = DenoiseProfile::Auto;
    int threads = 0;            // 0: TBB's default. The output is bit-identical for any thread count.
    bool wienerStep = true;     // false: return the basic (hard-thresholding) estimate
    ProgressFn progress;        // optional
};

struct DenoiseResult {
    ImageData image;            // U16 for U8/U16 input; F32 (not clamped) for F32 input
    double sigma = 0;           // the sigma used, 8-bit units
    DenoiseProfile profile = DenoiseProfile::Medium; // the profile used
};

// Denoises a 1-4 channel image: 1 = grey, 2 = grey+alpha, 3 = RGB, 4 = RGBA (alpha is copied).
// Colour goes through the opponent transform of [1] (Y = (R+G+B)/3, U = (R-B)/2, V = (R-2G+B)/4);
// grouping is done once, on Y, and shared by the three channels. F32 samples are taken on the [0,1]
// scale. Errors: empty image, a side under 16 px or over kMaxImageSide, more than 4 channels,
// NaN/Inf samples, sigma NaN or above 255. Sigma 0 returns the input converted, unchanged.
Result<DenoiseResult> denoiseCbm3d(const ImageData& image, const DenoiseSettings& settings = {});

} // namespace vitrine::pipeline::denoise
