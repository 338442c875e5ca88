#include "vitrine/colour.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vitrine::colour {
namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

Vec3 mul(const Mat3& m, const Vec3& v) {
    return {m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2], m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
            m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]};
}

Mat3 inverse(const Mat3& m) {
    const double a = m[0][0], b = m[0][1], c = m[0][2], d = m[1][0], e = m[1][1], f = m[1][2], g = m[2][0],
                 h = m[2][1], i = m[2][2];
    const double A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
    const double det = a * A + b * B + c * C;
    return {{{A / det, -(b * i - c * h) / det, (b * f - c * e) / det},
             {B / det, (a * i - c * g) / det, -(a * f - c * d) / det},
             {C / det, -(a * h - b * g) / det, (a * e - b * d) / det}}};
}

// RGB -> XYZ from the ITU-R BT.709 primaries and the D65 white chromaticity (IEC 61966-2-1 §3, Table 1),
// derived in full precision (SMPTE RP 177) rather than taken from the standard's 4-digit matrix, so that
// RGB (1,1,1) maps exactly to kWhiteD65 and Lab(white) is exactly (100, 0, 0).
Mat3 rgbToXyzFromPrimaries() {
    const double xy[3][2] = {{0.64, 0.33}, {0.30, 0.60}, {0.15, 0.06}};
    Mat3 p{};
    for (int j = 0; j < 3; ++j) {
        p[0][j] = xy[j][0] / xy[j][1];
        p[1][j] = 1.0;
        p[2][j] = (1.0 - xy[j][0] - xy[j][1]) / xy[j][1];
    }
    const Mat3 pi = inverse(p);
    const Vec3 s = mul(pi, kWhiteD65);
    Mat3 m{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[i][j] = p[i][j] * s[j];
    return m;
}
const Mat3 kSrgbToXyz = rgbToXyzFromPrimaries();
const Mat3 kXyzToSrgb = inverse(kSrgbToXyz);

// Bradford cone response matrix (ICC.1:2010 Annex E.3).
constexpr Mat3 kBradford{{{0.8951, 0.2664, -0.1614}, {-0.7502, 1.7135, 0.0367}, {0.0389, -0.0685, 1.0296}}};
const Mat3 kBradfordInv = inverse(kBradford);

constexpr double kEpsilon = 216.0 / 24389.0; // CIE 15:2004 exact (6/29)^3
constexpr double kKappa = 24389.0 / 27.0;    // (29/3)^3

double labF(double t) { return t > kEpsilon ? std::cbrt(t) : (kKappa * t + 16.0) / 116.0; }
double labFInv(double f) {
    const double f3 = f * f * f;
    return f3 > kEpsilon ? f3 : (116.0 * f - 16.0) / kKappa;
}
double deg(double rad) { return rad * 180.0 / std::numbers::pi; }
double rad(double deg) { return deg * std::numbers::pi / 180.0; }

} // namespace

double srgbEncode(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }
double srgbDecode(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }
Vec3 srgbEncode(const Vec3& c) { return {srgbEncode(c[0]), srgbEncode(c[1]), srgbEncode(c[2])}; }
Vec3 srgbDecode(const Vec3& c) { return {srgbDecode(c[0]), srgbDecode(c[1]), srgbDecode(c[2])}; }

Vec3 linearSrgbToXyz(const Vec3& rgb) { return mul(kSrgbToXyz, rgb); }
Vec3 xyzToLinearSrgb(const Vec3& xyz) { return mul(kXyzToSrgb, xyz); }

Vec3 adaptBradford(const Vec3& xyz, const Vec3& srcWhite, const Vec3& dstWhite) {
    const Vec3 s = mul(kBradford, srcWhite), d = mul(kBradford, dstWhite), c = mul(kBradford, xyz);
    return mul(kBradfordInv, Vec3{c[0] * d[0] / s[0], c[1] * d[1] / s[1], c[2] * d[2] / s[2]});
}

Vec3 xyzToLab(const Vec3& xyz, const Vec3& w) {
    const double fx = labF(xyz[0] / w[0]), fy = labF(xyz[1] / w[1]), fz = labF(xyz[2] / w[2]);
    return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

Vec3 labToXyz(const Vec3& lab, const Vec3& w) {
    const double fy = (lab[0] + 16.0) / 116.0, fx = fy + lab[1] / 500.0, fz = fy - lab[2] / 200.0;
    return {w[0] * labFInv(fx), w[1] * labFInv(fy), w[2] * labFInv(fz)};
}

Vec3 labD50ToLinearSrgb(const Vec3& lab) {
    return xyzToLinearSrgb(adaptBradford(labToXyz(lab, kWhiteD50), kWhiteD50, kWhiteD65));
}
Vec3 linearSrgbToLabD50(const Vec3& rgb) {
    return xyzToLab(adaptBradford(linearSrgbToXyz(rgb), kWhiteD65, kWhiteD50), kWhiteD50);
}

Vec3 cctToLinearSrgb(double kelvin) {
    const double T = std::clamp(kelvin, 1667.0, 25000.0);
    const double t = 1e3 / T, t2 = t * t, t3 = t2 * t;
    const double x = T <= 4000.0 ? -0.2661239 * t3 - 0.2343589 * t2 + 0.8776956 * t + 0.179910
                                 : -3.0258469 * t3 + 2.1070379 * t2 + 0.2226347 * t + 0.240390;
    const double x2 = x * x, x3 = x2 * x;
    const double y = T <= 2222.0   ? -1.1063814 * x3 - 1.34811020 * x2 + 2.18555832 * x - 0.20219683
                     : T <= 4000.0 ? -0.9549476 * x3 - 1.37418593 * x2 + 2.09137015 * x - 0.16748867
                                   : 3.0817580 * x3 - 5.87338670 * x2 + 3.75112997 * x - 0.37001483;
    return xyzToLinearSrgb({x / y, 1.0, (1.0 - x - y) / y}); // Y = 1
}

double deltaE2000(const Vec3& lab1, const Vec3& lab2) {
    // Sharma, Wu & Dalal (2005), "The CIEDE2000 color-difference formula: implementation notes".
    const double L1 = lab1[0], a1 = lab1[1], b1 = lab1[2];
    const double L2 = lab2[0], a2 = lab2[1], b2 = lab2[2];
    const double C1 = std::hypot(a1, b1), C2 = std::hypot(a2, b2);
    const double Cbar = 0.5 * (C1 + C2);
    const double Cbar7 = std::pow(Cbar, 7.0);
    const double G = 0.5 * (1.0 - std::sqrt(Cbar7 / (Cbar7 + std::pow(25.0, 7.0)))); // Eq. 4
    const double a1p = (1.0 + G) * a1, a2p = (1.0 + G) * a2;                           // Eq. 5
    const double C1p = std::hypot(a1p, b1), C2p = std::hypot(a2p, b2);                 // Eq. 6
    auto hue = [](double b, double ap) {                                               // Eq. 7
        if (b == 0.0 && ap == 0.0) return 0.0;
        double h = deg(std::atan2(b, ap));
        return h < 0.0 ? h + 360.0 : h;
    };
    const double h1p = hue(b1, a1p), h2p = hue(b2, a2p);
    const double dLp = L2 - L1, dCp = C2p - C1p; // Eqs. 8, 9
    double dhp = 0.0;                            // Eq. 10
    if (C1p * C2p != 0.0) {
        dhp = h2p - h1p;
        if (dhp > 180.0) dhp -= 360.0;
        else if (dhp < -180.0) dhp += 360.0;
    }
    const double dHp = 2.0 * std::sqrt(C1p * C2p) * std::sin(rad(dhp / 2.0)); // Eq. 11
    const double Lbarp = 0.5 * (L1 + L2), Cbarp = 0.5 * (C1p + C2p);          // Eqs. 12, 13
    double hbarp = h1p + h2p;                                                 // Eq. 14
    if (C1p * C2p != 0.0) {
        if (std::abs(h1p - h2p) <= 180.0) hbarp *= 0.5;
        else hbarp = (hbarp < 360.0) ? 0.5 * (hbarp + 360.0) : 0.5 * (hbarp - 360.0);
    }
    const double T = 1.0 - 0.17 * std::cos(rad(hbarp - 30.0)) + 0.24 * std::cos(rad(2.0 * hbarp)) +
                     0.32 * std::cos(rad(3.0 * hbarp + 6.0)) - 0.20 * std::cos(rad(4.0 * hbarp - 63.0)); // Eq. 15
    const double dTheta = 30.0 * std::exp(-std::pow((hbarp - 275.0) / 25.0, 2.0));                     // Eq. 16
    const double Cbarp7 = std::pow(Cbarp, 7.0);
    const double RC = 2.0 * std::sqrt(Cbarp7 / (Cbarp7 + std::pow(25.0, 7.0))); // Eq. 17
    const double Lm50 = (Lbarp - 50.0) * (Lbarp - 50.0);
    const double SL = 1.0 + 0.015 * Lm50 / std::sqrt(20.0 + Lm50); // Eq. 18
    const double SC = 1.0 + 0.045 * Cbarp;                         // Eq. 19
    const double SH = 1.0 + 0.015 * Cbarp * T;                     // Eq. 20
    const double RT = -std::sin(rad(2.0 * dTheta)) * RC;           // Eq. 21
    const double l = dLp / SL, c = dCp / SC, h = dHp / SH;
    return std::sqrt(l * l + c * c + h * h + RT * c * h); // Eq. 22
}

} // namespace vitrine::colour
