// colour_bench: the figures of issue 8 that are too slow for the test suite.
//   1. Leave-one-out mean/max ΔE00 of every fit method on synthetic cameras (1024x768 frames).
//   2. applyModel at 24 MP (6000x4000): seconds per megapixel, against cv::transform with the same
//      3x3 (the linear model) in the same process; the ratio is printed.
// Usage: colour_bench [DATA_DIR]   (a folder with colorchecker_refs.csv; default: the built-in data/colour copy)
#include "synthetic_chart.h"

#include "vitrine/pipeline/colour/calibrate.h"
#include "vitrine/pipeline/colour/chart_detect.h"
#include "vitrine/pipeline/colour/colour_apply.h"

#include <opencv2/core.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace vitrine;
using namespace vitrine::pipeline::colour;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

LinearImage decode(const ImageData& img) {
    LinearImage out(img.width, img.height);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < 3; ++c) out.pixel(x, y)[c] = float(colour::srgbDecode(img.get(x, y, c)));
    return out;
}

ChartCorners truth(const test::Mat3& h) {
    ChartCorners c;
    int i = 0;
    for (auto [u, v] : {std::pair{0.0, 0.0}, {5.0, 0.0}, {5.0, 3.0}, {0.0, 3.0}}) {
        const auto p = test::project(h, u, v);
        c[i++] = {p[0], p[1]};
    }
    return c;
}

} // namespace

int main(int argc, char** argv) {
    std::filesystem::path csv = argc > 1 ? std::filesystem::path(argv[1]) / "colorchecker_refs.csv" : std::filesystem::path();
    auto ref = loadReference(ReferenceSet::XRite2014, csv);
    if (!ref) {
        std::fprintf(stderr, "colour_bench: %s\n", ref.message().c_str());
        return 2;
    }
    struct Variant {
        const char* name;
        test::SyntheticCamera cam;
        bool detect;
    };
    std::vector<Variant> variants;
    variants.push_back({"phone (all defects, 8-bit), given corners", {}, false});
    variants.push_back({"phone (all defects, 8-bit), detected", {}, true});
    {
        test::SyntheticCamera c;
        c.toneExponent = 1.0, c.p3Boost = false, c.noise = 0.002, c.sixteenBit = true, c.vignetting = 0.1;
        variants.push_back({"linear camera (mixing + cast, 16-bit)", c, false});
    }
    {
        test::SyntheticCamera c;
        c.noise = 0.015, c.toneExponent = 0.85;
        variants.push_back({"noisy phone (noise 0.015, tone 0.85)", c, false});
    }
    {
        test::SyntheticCamera c;
        c.encodedSaturation = 1.25;
        variants.push_back({"vivid phone (all defects + 1.25x chroma on encoded values)", c, false});
    }
    std::printf("1. leave-one-out ΔE00 per method (reference xrite2014; synthetic 1024x768 frames)\n");
    for (const auto& v : variants) {
        test::SyntheticScene scene;
        scene.width = 1024, scene.height = 768;
        scene.chartToImage = test::chartPlacement(560, 400, 70, 17, 0.012, -0.01);
        const LinearImage img = decode(test::renderChartPhoto(ref->labD50, v.cam, scene));
        CalibrateSettings s;
        s.referenceCsv = csv;
        if (!v.detect) s.corners = truth(scene.chartToImage);
        const auto t0 = std::chrono::steady_clock::now();
        auto cal = calibrateChart(img, s);
        const double t = seconds(t0);
        if (!cal) {
            std::printf("  %s: FAILED: %s\n", v.name, cal.message().c_str());
            continue;
        }
        std::printf("  %s  (calibration %.2f s)\n", v.name, t);
        for (const auto& m : cal->report.scores)
            std::printf("    %-16s LOO mean %5.2f  max %5.2f   train mean %5.2f  max %5.2f\n",
                        (fitMethodName(m.method) + (m.tone ? "+tone" : "")).c_str(), m.looMean, m.looMax, m.trainMean,
                        m.trainMax);
        std::printf("    chosen %s: LOO mean %.2f max %.2f | train mean %.2f max %.2f | mean |dL*| %.2f | exposure %+.3f stops\n",
                    cal->report.method.c_str(), cal->report.de00LooMean, cal->report.de00LooMax, cal->report.de00Mean,
                    cal->report.de00Max, cal->report.deltaLMean, cal->report.exposureErrorStops);
    }
    std::printf("   seed's figures (mean ΔE00 after correction): iPhone X 3.49, Nikon D5200 2.74\n\n");

    // 1b. Detection on a 12 MP frame (4000x3000, chart at 10 % of it, rotated, tilted, warm cast).
    {
        test::SyntheticCamera c;
        c.whiteBalanceError = {1.25, 1.0, 0.7};
        test::SyntheticScene scene;
        scene.width = 4000, scene.height = 3000;
        const double pitch = std::sqrt(0.10 * 4000 * 3000 / 26.46);
        scene.chartToImage = test::chartPlacement(2300, 1300, pitch, 31, 0.02, -0.015);
        const LinearImage img = decode(test::renderChartPhoto(ref->labD50, c, scene));
        CalibrateSettings s;
        s.referenceCsv = csv;
        const auto t0 = std::chrono::steady_clock::now();
        auto cal = calibrateChart(img, s);
        const double t = seconds(t0);
        if (!cal) {
            std::printf("1b. detection at 12 MP: FAILED: %s\n\n", cal.message().c_str());
        } else {
            const auto tc = truth(scene.chartToImage);
            double worst = 0;
            for (int i = 0; i < 4; ++i)
                worst = std::max(worst, std::hypot(cal->report.corners[i].x - tc[i].x, cal->report.corners[i].y - tc[i].y));
            std::printf("1b. detection + calibration at 12 MP (chart 10 %% of the frame): %.2f s; worst corner error %.3f pitch; "
                        "%s LOO mean %.2f max %.2f\n\n",
                        t, worst / pitch, cal->report.method.c_str(), cal->report.de00LooMean, cal->report.de00LooMax);
        }
    }

    // 1c. Detection sweep: 640x480 frames, chart at 10, 5 and 2.5 % of the frame, every 30 degrees of
    // rotation, alternating tilts, a warm cast: how often the chart is found with all four corners
    // within 0.1 pitch, and the worst corner error among those found.
    for (double fraction : {0.10, 0.05, 0.025}) {
        int found = 0, accurate = 0, total = 0;
        double worstFound = 0;
        const auto t0 = std::chrono::steady_clock::now();
        for (int deg = 0; deg < 360; deg += 30) {
            test::SyntheticCamera c;
            c.whiteBalanceError = {1.2, 1.0, 0.75};
            c.seed = std::uint32_t(deg + 7);
            test::SyntheticScene scene;
            scene.width = 640, scene.height = 480;
            const double pitch = std::sqrt(fraction * 640 * 480 / 26.46);
            const double tilt = (deg / 30) % 2 ? 0.02 : -0.015;
            scene.chartToImage = test::chartPlacement(320 + 60 * std::cos(deg * 0.1), 240 + 40 * std::sin(deg * 0.1), pitch,
                                                      deg + 4, tilt, -tilt / 2);
            const LinearImage img = decode(test::renderChartPhoto(ref->labD50, c, scene));
            DetectSettings ds;
            ds.referenceCsv = csv;
            auto d = detectChartDetailed(img, ds);
            ++total;
            if (!d) continue;
            ++found;
            const auto tc = truth(scene.chartToImage);
            double worst = 0;
            for (int i = 0; i < 4; ++i)
                worst = std::max(worst, std::hypot(d->corners[i].x - tc[i].x, d->corners[i].y - tc[i].y) / pitch);
            worstFound = std::max(worstFound, worst);
            accurate += worst < 0.1;
        }
        std::printf("1c. detection sweep, chart %.1f %% of 640x480, 12 rotations: found %d/%d, corners within 0.1 pitch "
                    "%d/%d, worst found %.3f pitch (%.1f s)\n",
                    fraction * 100, found, total, accurate, total, worstFound, seconds(t0));
    }
    std::printf("\n");

    // 2. Speed at 24 MP.
    const int w = 6000, h = 4000;
    LinearImage big(w, h);
    for (size_t i = 0; i < big.rgb.size(); ++i) big.rgb[i] = float((i * 2654435761u % 1000) / 1000.0);
    std::printf("2. applyModel at %dx%d (%.0f MP)\n", w, h, w * h / 1e6);
    std::array<colour::Vec3, kPatchCount> cam;
    std::array<bool, kPatchCount> use;
    for (int k = 0; k < kPatchCount; ++k) cam[k] = colour::labD50ToLinearSrgb(ref->labD50[k]), use[k] = true;
    for (FitMethod m : {FitMethod::Linear, FitMethod::RootPoly2, FitMethod::RootPoly3, FitMethod::Poly2}) {
        auto model = fitOne(m, cam, use, *ref, false);
        if (!model) continue;
        auto t0 = std::chrono::steady_clock::now();
        const LinearImage out = applyModel(big, *model);
        const double t = seconds(t0);
        std::printf("  %-10s %.3f s = %.4f s/MP", fitMethodName(m).c_str(), t, t / (w * h / 1e6));
        if (m == FitMethod::Linear) {
            // The peer: the same 3x3 (XYZ->sRGB folded in) as cv::transform on a CV_32FC3 image.
            cv::Matx33f M;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) {
                    colour::Vec3 e{0, 0, 0};
                    e[j] = 1;
                    M(i, j) = float(model->toLinearSrgb(e)[i]);
                }
            cv::Mat src(h, w, CV_32FC3, big.rgb.data()), dst;
            t0 = std::chrono::steady_clock::now();
            cv::transform(src, dst, M);
            const double tp = seconds(t0);
            double maxDiff = 0;
            for (int i = 0; i < 1000; ++i) {
                const size_t p = size_t(i) * 23993 % (size_t(w) * h);
                for (int c = 0; c < 3; ++c)
                    maxDiff = std::max(maxDiff, double(std::abs(dst.ptr<float>()[p * 3 + c] - out.rgb[p * 3 + c])));
            }
            std::printf(" | cv::transform %.3f s = %.4f s/MP | ratio vitrine/opencv %.2f | max diff %.1e", tp,
                        tp / (w * h / 1e6), t / tp, maxDiff);
        }
        std::printf("\n");
    }
    auto model = fitOne(FitMethod::Linear, cam, use, *ref, false);
    const auto dir = std::filesystem::temp_directory_path();
    auto t0 = std::chrono::steady_clock::now();
    auto ok = writeCorrectedTiff(dir / "colour_bench_24mp.tif", applyModel(big, *model), false);
    std::printf("  apply + write 16-bit sRGB TIFF (zip): %.2f s = %.3f s/MP%s\n", seconds(t0), seconds(t0) / (w * h / 1e6),
                ok ? "" : (" FAILED: " + ok.message()).c_str());
    std::filesystem::remove(dir / "colour_bench_24mp.tif");
    return 0;
}
