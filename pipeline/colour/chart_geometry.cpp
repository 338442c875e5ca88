#include "vitrine/pipeline/colour/chart_geometry.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vitrine::pipeline::colour {

Point2 Homography::apply(Point2 p) const {
    const double w = m[6] * p.x + m[7] * p.y + m[8];
    return {(m[0] * p.x + m[1] * p.y + m[2]) / w, (m[3] * p.x + m[4] * p.y + m[5]) / w};
}

Homography Homography::inverse() const {
    Eigen::Matrix3d a;
    for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = m[i];
    const Eigen::Matrix3d b = a.inverse();
    Homography h;
    for (int i = 0; i < 9; ++i) h.m[i] = b(i / 3, i % 3);
    return h;
}

namespace {

// Chart coordinates of the four corner patches, in the corner order.
constexpr std::array<Point2, 4> kCornerUv{{{0, 0}, {5, 0}, {5, 3}, {0, 3}}};

double cross(Point2 o, Point2 a, Point2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

} // namespace

Result<Homography> chartHomography(const ChartCorners& c, int width, int height, int minPatchPixels,
                                   double sampleHalfSize) {
    for (const auto& p : c)
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) return makeError("chart corners: not finite numbers");
    for (int i = 0; i < 4; ++i)
        if (c[i].x < 0 || c[i].y < 0 || c[i].x > width || c[i].y > height)
            return makeError("chart corners: corner " + std::to_string(i + 1) + " (" + std::to_string(c[i].x) + ", " +
                             std::to_string(c[i].y) + ") lies outside the " + std::to_string(width) + "x" +
                             std::to_string(height) + " image");
    // Convex, with one winding: every consecutive triple turns the same way. A self-intersecting
    // quadrilateral means the corners are not in the order dark skin, bluish green, black, white.
    double sign = 0;
    for (int i = 0; i < 4; ++i) {
        const double z = cross(c[i], c[(i + 1) % 4], c[(i + 2) % 4]);
        if (z == 0 || (sign != 0 && (z > 0) != (sign > 0)))
            return makeError("chart corners: the quadrilateral is not convex; give the centres of the patches dark skin, "
                             "bluish green, black and white, in that order");
        sign = z;
    }
    // 4-point DLT with h33 = 1 (Hartley & Zisserman §4.1).
    Eigen::Matrix<double, 8, 8> a;
    Eigen::Matrix<double, 8, 1> b;
    for (int i = 0; i < 4; ++i) {
        const double u = kCornerUv[i].x, v = kCornerUv[i].y, x = c[i].x, y = c[i].y;
        a.row(2 * i) << u, v, 1, 0, 0, 0, -u * x, -v * x;
        a.row(2 * i + 1) << 0, 0, 0, u, v, 1, -u * y, -v * y;
        b(2 * i) = x;
        b(2 * i + 1) = y;
    }
    const Eigen::Matrix<double, 8, 1> h = a.fullPivLu().solve(b);
    Homography H;
    for (int i = 0; i < 8; ++i) H.m[i] = h(i);
    H.m[8] = 1;
    for (double v : H.m)
        if (!std::isfinite(v)) return makeError("chart corners: degenerate quadrilateral");
    // The smallest sample square (by the Jacobian's area at each patch centre) must hold enough pixels.
    double minArea = 1e300;
    for (int k = 0; k < kPatchCount; ++k) {
        const Point2 q{double(k % kChartColumns), double(k / kChartColumns)};
        const Point2 p0 = H.apply({q.x - sampleHalfSize, q.y - sampleHalfSize});
        const Point2 p1 = H.apply({q.x + sampleHalfSize, q.y - sampleHalfSize});
        const Point2 p2 = H.apply({q.x + sampleHalfSize, q.y + sampleHalfSize});
        const Point2 p3 = H.apply({q.x - sampleHalfSize, q.y + sampleHalfSize});
        const double area = 0.5 * std::abs(cross(p0, p1, p2) + cross(p0, p2, p3));
        minArea = std::min(minArea, area);
    }
    if (minArea < minPatchPixels)
        return makeError("chart corners: the chart is too small in the image (a patch's sample area is " +
                         std::to_string(minArea) + " pixels, at least " + std::to_string(minPatchPixels) + " needed)");
    return H;
}

std::array<Point2, kPatchCount> patchCentres(const Homography& H) {
    std::array<Point2, kPatchCount> out;
    for (int k = 0; k < kPatchCount; ++k) out[k] = H.apply({double(k % kChartColumns), double(k / kChartColumns)});
    return out;
}

Result<std::array<PatchSample, kPatchCount>> samplePatches(const LinearImage& image, const Homography& H,
                                                           const SamplingSettings& s) {
    const Homography inv = H.inverse();
    std::array<PatchSample, kPatchCount> out;
    std::array<double, kPatchCount> median{};
    std::array<std::vector<double>, kPatchCount> bright;
    for (int k = 0; k < kPatchCount; ++k) {
        const double cu = k % kChartColumns, cv = k / kChartColumns;
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (int j = 0; j < 4; ++j) {
            const Point2 p = H.apply({cu + ((j & 1) ? s.halfSize : -s.halfSize), cv + ((j & 2) ? s.halfSize : -s.halfSize)});
            x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
        }
        if (x0 < 0 || y0 < 0 || x1 > image.width || y1 > image.height)
            return makeError("patch " + std::to_string(k + 1) + " lies (partly) outside the image");
        struct Px {
            float r, g, b;
            double lum;
        };
        std::vector<Px> px;
        int clipped = 0;
        for (int y = int(std::floor(y0)); y <= int(std::ceil(y1)) && y < image.height; ++y)
            for (int x = int(std::floor(x0)); x <= int(std::ceil(x1)) && x < image.width; ++x) {
                const Point2 q = inv.apply({x + 0.5, y + 0.5});
                if (std::abs(q.x - cu) > s.halfSize || std::abs(q.y - cv) > s.halfSize) continue;
                const float* p = image.pixel(x, y);
                px.push_back({p[0], p[1], p[2], double(p[0]) + p[1] + p[2]});
                if (std::max({p[0], p[1], p[2]}) >= s.saturationLevel) ++clipped;
            }
        if (px.size() < 4) return makeError("patch " + std::to_string(k + 1) + " covers fewer than 4 pixels");
        std::sort(px.begin(), px.end(), [](const Px& a, const Px& b) { return a.lum < b.lum; });
        const size_t n = px.size();
        const size_t lo = size_t(std::floor(n * s.trim)), hi = std::max(lo + 1, n - lo);
        double sum[3] = {0, 0, 0};
        for (size_t i = lo; i < hi; ++i) sum[0] += px[i].r, sum[1] += px[i].g, sum[2] += px[i].b;
        auto& o = out[k];
        for (int c = 0; c < 3; ++c) o.rgb[c] = sum[c] / double(hi - lo);
        o.pixels = int(n);
        double m1 = 0, m2 = 0;
        for (const auto& q : px) m1 += q.lum, m2 += q.lum * q.lum;
        m1 /= double(n);
        o.deviation = std::sqrt(std::max(0.0, m2 / double(n) - m1 * m1));
        o.saturated = clipped > s.saturatedFraction * n;
        median[k] = px[n / 2].lum;
        o.spread = px[std::min(n - 1, size_t(0.9 * n))].lum - px[size_t(0.1 * n)].lum;
    }
    // Glare: a patch much less even than noise allows, or a non-white patch brighter than the white
    // one (no real surface on the chart reflects more than its white patch in any band).
    const double white = median[kWhitePatch];
    for (int k = 0; k < kPatchCount; ++k) {
        auto& o = out[k];
        o.spread /= (median[k] + 0.1 * white);
        o.glare = o.spread > s.glareSpread || (k != kWhitePatch && median[k] > 1.05 * white);
    }
    return out;
}

Result<void> checkNeutralRow(const std::array<PatchSample, kPatchCount>& samples) {
    for (int k = kWhitePatch; k < kBlackPatch; ++k) {
        const auto& a = samples[k].rgb;
        const auto& b = samples[k + 1].rgb;
        // Two clipped neutrals can read the same; otherwise each step is at least 2 % darker
        // (the real steps are 20-60 % in reflectance).
        const double margin = samples[k].saturated && samples[k + 1].saturated ? 1.0 : 1.02;
        if (!(a[0] + a[1] + a[2] >= margin * (b[0] + b[1] + b[2])))
            return makeError("no ColorChecker at the given place: the bottom row does not darken from white to black "
                             "(patch " + std::to_string(k + 1) + " is not brighter than patch " + std::to_string(k + 2) +
                             "); check the corner order dark skin, bluish green, black, white");
    }
    return {};
}

} // namespace vitrine::pipeline::colour
