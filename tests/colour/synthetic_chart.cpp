#include "synthetic_chart.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace vitrine::test {

namespace {

Mat3 mul(const Mat3& a, const Mat3& b) {
    Mat3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) c[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
    return c;
}

Mat3 inverse(const Mat3& m) {
    const double a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5], g = m[6], h = m[7], i = m[8];
    const double A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
    const double det = a * A + b * B + c * C;
    return {A / det, -(b * i - c * h) / det, (b * f - c * e) / det, B / det, (a * i - c * g) / det,
            -(a * f - c * d) / det, C / det, -(a * h - b * g) / det, (a * e - b * d) / det};
}

colour::Vec3 mulVec(const Mat3& m, const colour::Vec3& v) {
    return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
            m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}

// Display P3 (D65) linear -> linear sRGB: M_sRGB^-1 * M_P3, from the primaries of SMPTE EG 432-1 and
// IEC 61966-2-1 (both D65). Applying it to sRGB values is the "everything looks more saturated" of a
// phone that tags sRGB content as P3.
constexpr Mat3 kP3ToSrgb{1.2249, -0.2247, 0.0, -0.0420, 1.0419, 0.0, -0.0197, -0.0786, 1.0979};

} // namespace

Mat3 chartPlacement(double cx, double cy, double pitch, double rotationDeg, double px, double py) {
    const double r = rotationDeg * 3.14159265358979323846 / 180.0, c = std::cos(r), s = std::sin(r);
    const Mat3 centre{1, 0, -2.5, 0, 1, -1.5, 0, 0, 1};      // chart centre to the origin
    const Mat3 tilt{1, 0, 0, 0, 1, 0, px, py, 1};             // perspective
    const Mat3 place{pitch * c, -pitch * s, cx, pitch * s, pitch * c, cy, 0, 0, 1};
    return mul(place, mul(tilt, centre));
}

std::array<double, 2> project(const Mat3& h, double u, double v) {
    const double w = h[6] * u + h[7] * v + h[8];
    return {(h[0] * u + h[1] * v + h[2]) / w, (h[3] * u + h[4] * v + h[5]) / w};
}

std::string cornersArgument(const Mat3& h) {
    std::string out;
    for (auto [u, v] : {std::pair{0.0, 0.0}, {5.0, 0.0}, {5.0, 3.0}, {0.0, 3.0}}) {
        const auto p = project(h, u, v);
        if (!out.empty()) out += ",";
        out += std::to_string(p[0]) + "," + std::to_string(p[1]);
    }
    return out;
}

ImageData renderChartPhoto(const std::array<colour::Vec3, 24>& labD50, const SyntheticCamera& cam,
                           const SyntheticScene& scene) {
    std::array<colour::Vec3, 24> patch;
    for (int k = 0; k < 24; ++k) patch[k] = colour::labD50ToLinearSrgb(labD50[k]);
    const colour::Vec3 chartBody = colour::labD50ToLinearSrgb({22.0, 0.0, 0.0}); // the chart's black frame
    const Mat3 inv = inverse(scene.chartToImage);
    ImageData img(scene.width, scene.height, 3, cam.sixteenBit ? PixelType::U16 : PixelType::U8);
    std::mt19937 rng(cam.seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const double halfDiag = std::hypot(scene.width / 2.0, scene.height / 2.0);
    constexpr int kSub = 3; // 3x3 supersampling: anti-aliased patch edges, as a lens would give
    for (int y = 0; y < scene.height; ++y)
        for (int x = 0; x < scene.width; ++x) {
            colour::Vec3 scene3{0, 0, 0};
            for (int sy = 0; sy < kSub; ++sy)
                for (int sx = 0; sx < kSub; ++sx) {
                    const double px = x + (sx + 0.5) / kSub, py = y + (sy + 0.5) / kSub;
                    const auto uv = project(inv, px, py);
                    const double u = uv[0], v = uv[1];
                    colour::Vec3 c = scene.background;
                    // A faint texture on the backdrop so it is not one flat colour.
                    const double tex = 1.0 + 0.15 * std::sin(px * 0.07) * std::cos(py * 0.05);
                    for (double& ch : c) ch *= tex;
                    if (u > -0.62 && u < 5.62 && v > -0.62 && v < 3.62) {
                        c = chartBody;
                        const int col = int(std::lround(u)), row = int(std::lround(v));
                        if (col >= 0 && col < 6 && row >= 0 && row < 4 && std::abs(u - col) < 0.42 &&
                            std::abs(v - row) < 0.42) {
                            const int k = row * 6 + col;
                            c = patch[k];
                            // A specular highlight over part of one patch: a bright, uneven blob.
                            if (k == scene.glarePatch) {
                                const double d2 = (u - col - 0.1) * (u - col - 0.1) + (v - row + 0.05) * (v - row + 0.05);
                                const double spec = 1.6 * std::exp(-d2 / 0.01);
                                for (double& ch : c) ch += spec;
                            }
                        }
                    }
                    for (int i = 0; i < 3; ++i) scene3[i] += c[i] / (kSub * kSub);
                }
            const double r = std::hypot(x + 0.5 - scene.width / 2.0, y + 0.5 - scene.height / 2.0) / halfDiag;
            const double irradiance = cam.exposure * (1.0 - cam.vignetting * r * r);
            colour::Vec3 raw = mulVec(cam.mixing, scene3);
            for (int i = 0; i < 3; ++i) raw[i] *= irradiance * cam.whiteBalanceError[i];
            if (cam.p3Boost) raw = mulVec(kP3ToSrgb, raw);
            colour::Vec3 encoded;
            for (int i = 0; i < 3; ++i) encoded[i] = colour::srgbEncode(std::pow(std::clamp(raw[i], 0.0, 1.0), cam.toneExponent));
            // A "vivid" look: chroma pushed away from the grey of the same encoded lightness.
            const double grey = (encoded[0] + encoded[1] + encoded[2]) / 3.0;
            for (int i = 0; i < 3; ++i) {
                const double boosted = grey + cam.encodedSaturation * (encoded[i] - grey);
                img.set(x, y, i, float(boosted + cam.noise * gauss(rng)));
            }
        }
    return img;
}

} // namespace vitrine::test
