#include "vitrine/pipeline/colour/chart_detect.h"

#include "vitrine/pipeline/colour/colour_fit.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/mcc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vitrine::pipeline::colour {

namespace vc = vitrine::colour;

namespace {

// The detector wants 8-bit BGR. Expose so that the 99.5th percentile of the brightest channel lands
// at 0.9 (photos of charts are often dark in linear terms), then encode with the sRGB curve.
cv::Mat toDetectorImage(const LinearImage& img) {
    std::vector<float> peaks;
    peaks.reserve(size_t(img.width) * img.height / 16 + 1);
    for (size_t i = 0; i < size_t(img.width) * img.height; i += 16)
        peaks.push_back(std::max({img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2]}));
    const size_t q = size_t(0.995 * (peaks.size() - 1));
    std::nth_element(peaks.begin(), peaks.begin() + q, peaks.end());
    const double gain = peaks[q] > 0 ? 0.9 / peaks[q] : 1.0;
    std::vector<std::uint8_t> lut(4097);
    for (int i = 0; i <= 4096; ++i) lut[i] = std::uint8_t(std::lround(255 * vc::srgbEncode(i / 4096.0)));
    cv::Mat out(img.height, img.width, CV_8UC3);
    for (int y = 0; y < img.height; ++y) {
        auto* row = out.ptr<std::uint8_t>(y);
        for (int x = 0; x < img.width; ++x) {
            const float* p = img.pixel(x, y);
            for (int c = 0; c < 3; ++c) {
                const double v = std::clamp(p[c] * gain, 0.0, 1.0);
                row[3 * x + (2 - c)] = lut[int(std::lround(v * 4096))];
            }
        }
    }
    return out;
}

// Corner patch centres from an outer box whose corner 0 is at the dark-skin end and which runs
// towards bluish green, black and white. The patch centres sit at ((c + 0.5)/6, (r + 0.5)/4) of the
// box. chartHomography maps a 6x4 grid with its corners at u in {0, 5}, v in {0, 3}; given the box
// corners it is the box's own homography in those units, so the corner patches' centres are at
// u = 5 * 0.5/6 or 5 * 5.5/6 and v = 3 * 0.5/4 or 3 * 3.5/4.
Result<ChartCorners> cornersFromBox(const std::array<Point2, 4>& box, int w, int h) {
    auto H = chartHomography(box, w, h, 0, 0.0);
    if (!H) return H.error();
    const double u0 = 5 * 0.5 / 6, u1 = 5 * 5.5 / 6, v0 = 3 * 0.5 / 4, v1 = 3 * 3.5 / 4;
    return ChartCorners{H->apply({u0, v0}), H->apply({u1, v0}), H->apply({u1, v1}), H->apply({u0, v1})};
}

struct Scored {
    ChartCorners corners;
    double de = std::numeric_limits<double>::infinity();
};

// Mean training ΔE00 of a linear fit at these corners (infinity when the corners are unusable or
// the bottom row is not a white-to-black ramp). The linear model has 9 unknowns for 24 patches, so
// a wrong labelling cannot fit well.
double scoreCorners(const LinearImage& img, const ChartCorners& c, const ChartReference& ref, double halfSize) {
    auto H = chartHomography(c, img.width, img.height, 4, halfSize);
    if (!H) return std::numeric_limits<double>::infinity();
    SamplingSettings s;
    s.halfSize = halfSize;
    auto samples = samplePatches(img, *H, s);
    if (!samples || !checkNeutralRow(*samples)) return std::numeric_limits<double>::infinity();
    std::array<vc::Vec3, kPatchCount> cam;
    std::array<bool, kPatchCount> use;
    for (int k = 0; k < kPatchCount; ++k) cam[k] = (*samples)[k].rgb, use[k] = true;
    auto m = fitOne(FitMethod::Linear, cam, use, ref, false);
    if (!m) return std::numeric_limits<double>::infinity();
    double sum = 0;
    for (int k = 0; k < kPatchCount; ++k) sum += vc::deltaE2000(m->toLabD50(cam[k]), ref.labD50[k]);
    return sum / kPatchCount;
}

// Unevenness of the patches under a sample square nearly as large as a patch (0.38 of the 0.42
// half-pitch): the sum of the relative brightness deviations. It is smallest when every square
// lies inside its patch; a standard deviation (not a percentile spread) so that the few pixels
// a small misplacement brings in from the frame count.
double unevenness(const LinearImage& img, const ChartCorners& c) {
    auto H = chartHomography(c, img.width, img.height, 4, 0.38);
    if (!H) return std::numeric_limits<double>::infinity();
    SamplingSettings s;
    s.halfSize = 0.38;
    s.trim = 0.0;
    auto samples = samplePatches(img, *H, s);
    if (!samples) return std::numeric_limits<double>::infinity();
    const auto& w = (*samples)[kWhitePatch].rgb;
    const double white = w[0] + w[1] + w[2];
    double sum = 0;
    for (const auto& p : *samples) sum += p.deviation / (p.rgb[0] + p.rgb[1] + p.rgb[2] + 0.1 * white);
    return sum;
}

// Coordinate descent on the eight corner coordinates with a shrinking step (from 1/4 of a patch
// pitch to 1/32), keeping a move only when the patches get more even.
ChartCorners refineCorners(const LinearImage& img, ChartCorners c) {
    const double pitch = std::hypot(c[1].x - c[0].x, c[1].y - c[0].y) / 5.0;
    double best = unevenness(img, c);
    for (double step = pitch / 4; step >= pitch / 32; step /= 2) {
        bool moved = true;
        for (int round = 0; round < 6 && moved; ++round) {
            moved = false;
            for (int i = 0; i < 8; ++i) {
                for (double d : {step, -step}) {
                    ChartCorners t = c;
                    (i & 1 ? t[i / 2].y : t[i / 2].x) += d;
                    const double u = unevenness(img, t);
                    if (u < best) best = u, c = t, moved = true;
                }
            }
        }
    }
    return c;
}

} // namespace

Result<Detection> detectChartDetailed(const LinearImage& image, const DetectSettings& settings) {
    if (image.empty()) return makeError("no ColorChecker found: the image is empty");
    auto ref = loadReference(ReferenceSet::XRite2014, settings.referenceCsv);
    if (!ref) return ref.error();
    cv::Mat bgr = toDetectorImage(image);
    // mcc's cost grows with the pixel count; large photos are searched at most kDetectSide pixels
    // across and the boxes scaled back (the refinement below works at full resolution).
    constexpr int kDetectSide = 1600;
    double scale = 1.0;
    if (std::max(image.width, image.height) > kDetectSide) {
        scale = double(std::max(image.width, image.height)) / kDetectSide;
        cv::Mat small;
        cv::resize(bgr, small, cv::Size(int(std::lround(image.width / scale)), int(std::lround(image.height / scale))), 0, 0,
                   cv::INTER_AREA);
        bgr = small;
    }
    auto detector = cv::mcc::CCheckerDetector::create();
    bool found = false;
    try {
        found = detector->process(bgr, cv::mcc::MCC24, settings.maxCharts);
    } catch (const cv::Exception& e) {
        return makeError(std::string("no ColorChecker found: the OpenCV mcc detector failed: ") + e.what());
    }
    if (!found) return makeError("no ColorChecker found in the image (give its corners with --corners)");
    Scored best;
    int rejected = 0;
    for (const auto& checker : detector->getListColorChecker()) {
        const auto box = checker->getBox();
        if (box.size() != 4) { ++rejected; continue; }
        std::array<Point2, 4> b;
        bool bad = false;
        for (int i = 0; i < 4; ++i) {
            b[i] = {double(box[i].x) * scale, double(box[i].y) * scale};
            // mcc 4.6 sometimes returns (0,0) corners; no real chart corner sits exactly there.
            if (!std::isfinite(b[i].x) || !std::isfinite(b[i].y) || (std::abs(b[i].x) < scale && std::abs(b[i].y) < scale) ||
                b[i].x < 0 || b[i].y < 0 || b[i].x > image.width || b[i].y > image.height)
                bad = true;
        }
        if (bad) { ++rejected; continue; }
        // Eight labellings: four starting corners times two windings; the colours decide.
        for (int start = 0; start < 4; ++start)
            for (int dir : {1, 3}) {
                std::array<Point2, 4> q;
                for (int i = 0; i < 4; ++i) q[i] = b[(start + dir * i) % 4];
                auto corners = cornersFromBox(q, image.width, image.height);
                if (!corners) continue;
                const double de = scoreCorners(image, *corners, *ref, 0.2);
                if (de < best.de) best = {*corners, de};
            }
    }
    if (!std::isfinite(best.de) || best.de > settings.maxFitDe00)
        return makeError("no ColorChecker found: the detector proposed " +
                         std::to_string(detector->getListColorChecker().size()) + " chart(s) (" +
                         std::to_string(rejected) +
                         " with invalid corners) but none has ColorChecker colours; give the corners with --corners");
    Detection d{best.corners, best.de};
    if (settings.refine) {
        const ChartCorners refined = refineCorners(image, best.corners);
        const double de = scoreCorners(image, refined, *ref, 0.2);
        if (de <= best.de * 1.05) d = {refined, de};
    }
    return d;
}

} // namespace vitrine::pipeline::colour
