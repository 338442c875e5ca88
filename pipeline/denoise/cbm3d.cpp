// CBM3D: parameters, profiles, conversions and the opponent colour transform around the two BM3D
// steps of cbm3d_core.cpp. References are the list in cbm3d.h.
#include "vitrine/pipeline/denoise/cbm3d.h"

#include "cbm3d_core.h"
#include "vitrine/pipeline/denoise/noise.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <cstring>

namespace vitrine::pipeline::denoise {

Result<DenoiseProfile> parseDenoiseProfile(const std::string& name) {
    if (name == "auto") return DenoiseProfile::Auto;
    if (name == "low") return DenoiseProfile::Low;
    if (name == "medium") return DenoiseProfile::Medium;
    if (name == "high") return DenoiseProfile::High;
    return makeError("unknown denoise profile '" + name + "' (expected auto, low, medium or high)");
}

std::string denoiseProfileName(DenoiseProfile profile) {
    switch (profile) {
    case DenoiseProfile::Auto: return "auto";
    case DenoiseProfile::Low: return "low";
    case DenoiseProfile::Medium: return "medium";
    case DenoiseProfile::High: return "high";
    }
    return "auto";
}

double snrDbForSigma(double sigma) { return 20.0 * std::log10(255.0 / std::max(sigma, 1e-6)); }

DenoiseProfile profileForSnr(double snrDb) {
    if (snrDb >= 28.0) return DenoiseProfile::Low;
    if (snrDb > snrDbForSigma(40.0)) return DenoiseProfile::Medium;
    return DenoiseProfile::High;
}

namespace {

// The opponent transform of [1] §2 (as in Dabov's reference code): Y = (R+G+B)/3, U = (R-B)/2,
// V = (R-2G+B)/4, and its exact inverse. A channel's noise sigma is the input sigma times the norm
// of its row: sigma/sqrt(3), sigma/sqrt(2), sigma*sqrt(6)/4.
constexpr double kOpp[3][3] = {{1.0 / 3, 1.0 / 3, 1.0 / 3}, {0.5, 0.0, -0.5}, {0.25, -0.5, 0.25}};
constexpr double kOppInv[3][3] = {{1.0, 1.0, 2.0 / 3}, {1.0, 0.0, -4.0 / 3}, {1.0, -1.0, 2.0 / 3}};

double rowNorm(int c) { return std::sqrt(kOpp[c][0] * kOpp[c][0] + kOpp[c][1] * kOpp[c][1] + kOpp[c][2] * kOpp[c][2]); }

} // namespace

Cbm3dParams cbm3dParams(DenoiseProfile profile, double sigma, int colourChannels) {
    if (profile == DenoiseProfile::Auto) profile = profileForSnr(snrDbForSigma(sigma));
    Cbm3dParams p;
    // [3] §3 and its code: tau_match switches on the grouping channel's sigma (Y's in colour) at 35;
    // grey images, whose grouping channel carries all the noise, get three times the threshold.
    const double sigmaGroup = colourChannels == 3 ? sigma * rowNorm(0) : sigma;
    const float greyFactor = colourChannels == 3 ? 1.0f : 3.0f;
    p.hard.tauMatch = greyFactor * (sigmaGroup < 35.0 ? 2500.0f : 5000.0f);
    p.wiener.tauMatch = sigmaGroup < 35.0 ? 400.0f : 3500.0f;
    p.hard.maxGroup = 16;
    p.wiener.maxGroup = 32;
    p.hard.step = p.wiener.step = 3;
    p.hard.searchRadius = p.wiener.searchRadius = 16;
    p.hard.patchSize = p.wiener.patchSize = 8;
    if (profile == DenoiseProfile::Low) p.wiener.maxGroup = 16;
    // [3] §3: with the DCT, sigma >= 40 takes 12x12 patches.
    if (profile == DenoiseProfile::High) p.hard.patchSize = p.wiener.patchSize = 12;
    return p;
}

Result<DenoiseResult> denoiseCbm3d(const ImageData& image, const DenoiseSettings& settings) {
    if (image.empty() || image.channels <= 0) return makeError("denoise: empty image");
    if (image.channels > 4) return makeError("denoise: " + std::to_string(image.channels) + " channels (1 to 4 supported)");
    if (image.width < 16 || image.height < 16)
        return makeError("denoise: image " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                         " is smaller than 16x16");
    if (image.width > kMaxImageSide || image.height > kMaxImageSide) return makeError("denoise: image side over kMaxImageSide");
    if (image.bytes.size() != image.sampleCount() * bytesPerSample(image.type))
        return makeError("denoise: pixel buffer size does not match the image size");
    if (std::isnan(settings.sigma) || settings.sigma > 255.0)
        return makeError("denoise: sigma " + std::to_string(settings.sigma) + " is not in 0..255 (8-bit units)");

    const int colour = image.channels >= 3 ? 3 : 1;
    for (size_t i = 0; image.type == PixelType::F32 && i < image.sampleCount(); ++i) {
        float v;
        std::memcpy(&v, image.bytes.data() + 4 * i, 4);
        if (!std::isfinite(v)) {
            const size_t px = i / size_t(image.channels);
            return makeError("denoise: NaN or infinite sample at (" + std::to_string(px % size_t(image.width)) + ", " +
                             std::to_string(px / size_t(image.width)) + ")");
        }
    }

    DenoiseResult result;
    result.sigma = settings.sigma;
    if (settings.sigma < 0) {
        auto est = estimateNoiseSigma(image);
        if (!est) return est.error();
        result.sigma = *est;
    }
    result.profile = settings.profile == DenoiseProfile::Auto ? profileForSnr(snrDbForSigma(result.sigma)) : settings.profile;

    const PixelType outType = image.type == PixelType::F32 ? PixelType::F32 : PixelType::U16;
    result.image = ImageData(image.width, image.height, image.channels, outType);
    // Alpha (channel 1 of grey+alpha, 3 of RGBA) and, for sigma 0, everything is copied as it is.
    const int firstCopied = result.sigma > 1e-3 ? colour : 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            for (int c = firstCopied; c < image.channels; ++c) result.image.set(x, y, c, image.get(x, y, c));
    if (firstCopied == 0) return result;

    detail::CoreJob job;
    job.params = cbm3dParams(result.profile, result.sigma, colour);
    for (int c = 0; c < colour; ++c) job.sigma[size_t(c)] = float(colour == 3 ? result.sigma * rowNorm(c) : result.sigma);
    job.wienerStep = settings.wienerStep;
    job.threads = settings.threads;
    job.progress = settings.progress;

    // Samples on the 8-bit scale, opponent-transformed in colour, into padded planes.
    const int pad = std::max(job.params.hard.searchRadius, job.params.wiener.searchRadius);
    detail::PaddedPlanes noisy;
    noisy.allocate(image.width, image.height, pad, colour);
    tbb::parallel_for(0, image.height, [&](int y) {
        const size_t row = size_t(y + pad) * noisy.stride + pad;
        for (int x = 0; x < image.width; ++x) {
            if (colour == 1) {
                noisy.plane(0)[row + x] = image.get(x, y, 0) * 255.0f;
                continue;
            }
            const double r = image.get(x, y, 0) * 255.0, g = image.get(x, y, 1) * 255.0, b = image.get(x, y, 2) * 255.0;
            for (int c = 0; c < 3; ++c) noisy.plane(c)[row + x] = float(kOpp[c][0] * r + kOpp[c][1] * g + kOpp[c][2] * b);
        }
    });
    noisy.mirrorBorder();
    detail::PaddedPlanes out;
    detail::runCbm3d(noisy, out, job);
    noisy = {}; // release before the output conversion
    tbb::parallel_for(0, image.height, [&](int y) {
        const size_t row = size_t(y + pad) * out.stride + pad;
        for (int x = 0; x < image.width; ++x) {
            if (colour == 1) {
                result.image.set(x, y, 0, out.plane(0)[row + x] / 255.0f);
                continue;
            }
            const double yy = out.plane(0)[row + x], u = out.plane(1)[row + x], v = out.plane(2)[row + x];
            for (int c = 0; c < 3; ++c)
                result.image.set(x, y, c, float((kOppInv[c][0] * yy + kOppInv[c][1] * u + kOppInv[c][2] * v) / 255.0));
        }
    });
    if (settings.progress) settings.progress("denoise", 1.0);
    return result;
}

} // namespace vitrine::pipeline::denoise
