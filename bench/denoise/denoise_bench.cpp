// Denoise benchmark (issue 9, "Quality", "Speed", "Memory").
//   denoise_bench quality [--data DIR]   PSNR of CBM3D on skimage's camera (grey) and astronaut
//                                        (colour) at sigma 15, 25, 50 (fixed-seed Gaussian noise)
//   denoise_bench speed [--data DIR] [--threads N] [--no-peer]
//                                        a 4032x3024 frame tiled from astronaut + sigma 25 noise:
//                                        CBM3D and OpenCV fastNlMeansDenoisingColored, s/MP, PSNR,
//                                        the ratio, peak RSS (getrusage ru_maxrss)
// The noisy images are kept in float and not clipped, as the IPOL reference does (Lebrun 2012).
#include "vitrine/image.h"
#include "vitrine/pipeline/denoise/cbm3d.h"
#include "vitrine/pipeline/denoise/noise.h"

#include <opencv2/core.hpp>
#include <opencv2/photo.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

using namespace vitrine;
using namespace vitrine::pipeline::denoise;

namespace {

double peakRssMb() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return double(ru.ru_maxrss) / 1024.0; // Linux: kilobytes
}

// F32 image in [0,1] from any image (RGB, or grey when grey = true).
ImageData toFloat(const ImageData& in, bool grey) {
    const int c = grey ? 1 : 3;
    ImageData out(in.width, in.height, c, PixelType::F32);
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x)
            for (int k = 0; k < c; ++k) out.set(x, y, k, in.get(x, y, std::min(k, in.channels - 1)));
    return out;
}

bool gClip = false; // --clip: noisy image clipped to [0,255] and rounded, as an 8-bit file would hold it

ImageData addNoise(const ImageData& clean, double sigma, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0.0f, float(sigma / 255.0));
    ImageData out = clean;
    for (int y = 0; y < clean.height; ++y)
        for (int x = 0; x < clean.width; ++x)
            for (int c = 0; c < clean.channels; ++c) {
                float v = clean.get(x, y, c) + n(rng);
                if (gClip) v = std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f) / 255.0f;
                out.set(x, y, c, v);
            }
    return out;
}

double psnr(const ImageData& a, const ImageData& b) {
    double se = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < a.channels; ++c) {
                const double va = std::clamp(double(a.get(x, y, c)), 0.0, 1.0) * 255.0;
                const double vb = std::clamp(double(b.get(x, y, c)), 0.0, 1.0) * 255.0;
                se += (va - vb) * (va - vb);
            }
    const double mse = se / double(a.sampleCount());
    return 10.0 * std::log10(255.0 * 255.0 / mse);
}

// Process CPU time (user + system, all threads), seconds: robust to other load on the machine.
double cpuSeconds() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int quality(const std::string& data, int threads) {
    std::printf("image      sigma  noisy_dB  cbm3d_dB  basic_dB  seconds  sigma_estimate\n");
    for (const char* name : {"camera", "astronaut"}) {
        auto img = readImage(data + "/" + name + ".png");
        if (!img) {
            std::fprintf(stderr, "%s\n", img.message().c_str());
            return 2;
        }
        const ImageData clean = toFloat(*img, std::strcmp(name, "camera") == 0);
        for (double sigma : {15.0, 25.0, 50.0}) {
            const ImageData noisy = addNoise(clean, sigma, 1234u);
            DenoiseSettings s;
            s.sigma = sigma;
            s.threads = threads;
            s.profile = sigma >= 40 ? DenoiseProfile::High : DenoiseProfile::Medium; // [3]'s two sets
            const auto t0 = std::chrono::steady_clock::now();
            auto out = denoiseCbm3d(noisy, s);
            const double t = seconds(t0);
            s.wienerStep = false;
            auto basic = denoiseCbm3d(noisy, s);
            if (!out || !basic) return 2;
            auto est = estimateNoiseSigma(noisy);
            std::printf("%-10s %5.0f  %8.2f  %8.2f  %8.2f  %7.2f  %14.2f\n", name, sigma, psnr(noisy, clean), psnr(out->image, clean),
                        psnr(basic->image, clean), t, est ? *est : -1.0);
        }
    }
    return 0;
}

int speed(const std::string& data, int threads, bool peer) {
    auto img = readImage(data + "/astronaut.png");
    if (!img) {
        std::fprintf(stderr, "%s\n", img.message().c_str());
        return 2;
    }
    const ImageData tile = toFloat(*img, false);
    constexpr int kW = 4032, kH = 3024;
    constexpr double kSigma = 25.0;
    // Tile by mirroring so the frame has no seams (a seam would be an easy edge for both).
    ImageData clean(kW, kH, 3, PixelType::F32);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            const int tx = (x / tile.width) % 2 ? tile.width - 1 - x % tile.width : x % tile.width;
            const int ty = (y / tile.height) % 2 ? tile.height - 1 - y % tile.height : y % tile.height;
            for (int c = 0; c < 3; ++c) clean.set(x, y, c, tile.get(tx, ty, c));
        }
    const ImageData noisy = addNoise(clean, kSigma, 99u);
    // The 16-bit frame the CLI would read (RAW -> 16-bit TIFF -> denoise).
    ImageData noisy16(kW, kH, 3, PixelType::U16);
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            for (int c = 0; c < 3; ++c) noisy16.set(x, y, c, noisy.get(x, y, c));
    const double mp = double(kW) * kH / 1e6;
    const double rssBefore = peakRssMb();

    DenoiseSettings s;
    s.sigma = kSigma;
    s.threads = threads;
    const double c0 = cpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    auto out = denoiseCbm3d(noisy16, s);
    const double tCbm = seconds(t0);
    const double cpuCbm = cpuSeconds() - c0;
    const double rssAfter = peakRssMb();
    if (!out) {
        std::fprintf(stderr, "%s\n", out.message().c_str());
        return 2;
    }
    const double pCbm = psnr(out->image, clean);
    std::printf("frame %dx%d (%.1f MP), sigma %.0f, threads %d\n", kW, kH, mp, kSigma, threads);
    std::printf("cbm3d: %.2f s, %.2f s/MP wall, %.2f CPU-s/MP, PSNR %.2f dB (noisy %.2f dB)\n", tCbm, tCbm / mp, cpuCbm / mp, pCbm,
                psnr(noisy16, clean));
    std::printf("peak RSS: %.0f MB before denoising, %.0f MB after (denoiser's share %.0f MB)\n", rssBefore, rssAfter,
                rssAfter - rssBefore);
    if (peer) {
        cv::Mat m(kH, kW, CV_8UC3), d;
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x)
                for (int c = 0; c < 3; ++c)
                    m.at<cv::Vec3b>(y, x)[2 - c] = cv::saturate_cast<uchar>(std::lround(noisy.get(x, y, c) * 255.0f));
        if (threads > 0) cv::setNumThreads(threads);
        const double c1 = cpuSeconds();
        const auto t1 = std::chrono::steady_clock::now();
        // h = hColor = sigma-ish strength for sigma 25 (OpenCV's docs: h ~ noise level); 7/21 windows.
        cv::fastNlMeansDenoisingColored(m, d, float(kSigma), float(kSigma), 7, 21);
        const double tNlm = seconds(t1);
        const double cpuNlm = cpuSeconds() - c1;
        ImageData nlm(kW, kH, 3, PixelType::F32);
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x)
                for (int c = 0; c < 3; ++c) nlm.set(x, y, c, d.at<cv::Vec3b>(y, x)[2 - c] / 255.0f);
        std::printf("opencv fastNlMeansDenoisingColored: %.2f s, %.2f s/MP wall, %.2f CPU-s/MP, PSNR %.2f dB\n", tNlm, tNlm / mp,
                    cpuNlm / mp, psnr(nlm, clean));
        std::printf("ratio cbm3d/nlm: wall %.2f, CPU %.2f; PSNR gain %.2f dB\n", tCbm / tNlm, cpuCbm / cpuNlm, pCbm - psnr(nlm, clean));
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    std::string mode = argc > 1 ? argv[1] : "quality";
    std::string data = "/usr/lib/python3/dist-packages/skimage/data";
    int threads = 0;
    bool peer = true;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--data" && i + 1 < argc) data = argv[++i];
        else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
        else if (a == "--no-peer") peer = false;
        else if (a == "--clip") gClip = true;
        else {
            std::fprintf(stderr, "usage: denoise_bench quality|speed [--data DIR] [--threads N] [--no-peer] [--clip]\n");
            return 2;
        }
    }
    if (mode == "quality") return quality(data, threads);
    if (mode == "speed") return speed(data, threads, peer);
    std::fprintf(stderr, "usage: denoise_bench quality|speed [--data DIR] [--threads N] [--no-peer] [--clip]\n");
    return 2;
}
