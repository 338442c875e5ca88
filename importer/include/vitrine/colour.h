#pragma once
// Colour science shared by every module (docs/architecture.md, "Units and conventions"):
//   scene-linear Rec.709/sRGB primaries, D65 white; display encoding is the exact IEC 61966-2-1 curve;
//   ColorChecker references are CIELAB under D50, adapted to D65 with the Bradford transform;
//   colour differences are CIEDE2000 (Sharma, Wu & Dalal 2005).
// All functions are pure and accept any finite input; NaN in gives NaN out.
#include <array>

namespace vitrine::colour {

using Vec3 = std::array<double, 3>;

// IEC 61966-2-1:1999 §5.2 (encoding) and §5.3 (decoding). Not pow(1/2.2).
double srgbEncode(double linear);
double srgbDecode(double encoded);
Vec3 srgbEncode(const Vec3& linear);
Vec3 srgbDecode(const Vec3& encoded);

// Reference whites, XYZ with Y = 1, from their chromaticities: D65 (0.3127, 0.3290) as IEC 61966-2-1
// specifies; D50 (0.3457, 0.3585) as CIE 15:2004 and ICC.1 specify.
inline constexpr Vec3 kWhiteD65{0.3127 / 0.3290, 1.0, (1.0 - 0.3127 - 0.3290) / 0.3290};
inline constexpr Vec3 kWhiteD50{0.3457 / 0.3585, 1.0, (1.0 - 0.3457 - 0.3585) / 0.3585};

// Linear sRGB (D65) <-> CIE XYZ (D65), IEC 61966-2-1 §5.2 matrix.
Vec3 linearSrgbToXyz(const Vec3& rgb);
Vec3 xyzToLinearSrgb(const Vec3& xyz);

// Bradford chromatic adaptation (Lam 1985; ICC.1:2010 Annex E) between two whites.
Vec3 adaptBradford(const Vec3& xyz, const Vec3& srcWhite, const Vec3& dstWhite);

// CIE 1976 L*a*b* relative to the given white (CIE 15:2004 §8.2.1).
Vec3 xyzToLab(const Vec3& xyz, const Vec3& white);
Vec3 labToXyz(const Vec3& lab, const Vec3& white);

// Convenience: CIELAB under D50 (ColorChecker references) <-> linear sRGB (D65), Bradford-adapted.
Vec3 labD50ToLinearSrgb(const Vec3& lab);
Vec3 linearSrgbToLabD50(const Vec3& rgb);

// Colour of a blackbody of correlated colour temperature `kelvin` (1667 K .. 25000 K; clamped), as linear
// sRGB scaled to luminance Y = 1, so that a light's photometric intensity is unchanged by its colour.
// Chromaticity from the cubic-spline fit of the Planckian locus (Kim et al. 2002, US patent 7024034,
// as in Wikipedia's "Planckian locus"); the seed's lights are 4000 K.
Vec3 cctToLinearSrgb(double kelvin);

// CIEDE2000 colour difference (Sharma, Wu & Dalal 2005, Eqs. 1-20), kL = kC = kH = 1.
double deltaE2000(const Vec3& lab1, const Vec3& lab2);

} // namespace vitrine::colour
