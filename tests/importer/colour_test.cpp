#include "vitrine/colour.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace vitrine;
using namespace vitrine::colour;

TEST(Colour, ciede2000MatchesAllSharmaWuDalalPairs) {
    const auto csv = test::readCsv(test::sharedDataDir() / "ciede2000_sharma.csv");
    ASSERT_EQ(csv.rows.size(), 34u);
    for (size_t i = 0; i < csv.rows.size(); ++i) {
        const auto& r = csv.rows[i];
        const Vec3 a{std::stod(r[0]), std::stod(r[1]), std::stod(r[2])};
        const Vec3 b{std::stod(r[3]), std::stod(r[4]), std::stod(r[5])};
        const double expected = std::stod(r[6]);
        // The published values have 4 decimals; the formula is symmetric.
        EXPECT_NEAR(deltaE2000(a, b), expected, 1e-4) << "pair " << i + 1;
        EXPECT_NEAR(deltaE2000(b, a), expected, 1e-4) << "pair " << i + 1 << " swapped";
    }
}

TEST(Colour, srgbEncodingIsTheExactIecPiecewiseCurve) {
    // IEC 61966-2-1 §5.2: linear segment below 0.0031308, 1.055 c^(1/2.4) - 0.055 above.
    EXPECT_DOUBLE_EQ(srgbEncode(0.0), 0.0);
    EXPECT_DOUBLE_EQ(srgbEncode(1.0), 1.0);
    EXPECT_NEAR(srgbEncode(0.0031308), 0.0031308 * 12.92, 1e-9);
    EXPECT_NEAR(srgbEncode(0.18), 0.461356, 1e-6);  // mid grey encodes to 117.6/255, not 0.4587 (gamma 2.2)
    EXPECT_GT(std::abs(srgbEncode(0.18) - std::pow(0.18, 1 / 2.2)), 1e-3);
    for (double v = 0; v <= 1.0; v += 1.0 / 255.0) EXPECT_NEAR(srgbDecode(srgbEncode(v)), v, 1e-12);
}

TEST(Colour, d65WhiteMapsToLabWhiteAndBradfordPreservesWhite) {
    const Vec3 lab = linearSrgbToLabD50({1.0, 1.0, 1.0});
    EXPECT_NEAR(lab[0], 100.0, 1e-3);
    EXPECT_NEAR(lab[1], 0.0, 1e-2);
    EXPECT_NEAR(lab[2], 0.0, 1e-2);
    const Vec3 w = adaptBradford(kWhiteD65, kWhiteD65, kWhiteD50);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(w[i], kWhiteD50[i], 1e-9);
}

TEST(Colour, labRoundTripsThroughLinearSrgb) {
    for (const Vec3 lab : {Vec3{38.44, 13.61, 14.53}, Vec3{50, -20, 30}, Vec3{96.5, -0.4, 1.2}, Vec3{5, 1, -1}}) {
        const Vec3 back = linearSrgbToLabD50(labD50ToLinearSrgb(lab));
        EXPECT_LT(deltaE2000(lab, back), 1e-6);
    }
}

TEST(Colour, correlatedColourTemperatureHasUnitLuminanceAndTheRightHue) {
    for (double k : {2700.0, 4000.0, 6504.0, 10000.0}) {
        const Vec3 rgb = cctToLinearSrgb(k);
        EXPECT_NEAR(linearSrgbToXyz(rgb)[1], 1.0, 1e-9) << k;
    }
    const Vec3 warm = cctToLinearSrgb(2700), d65 = cctToLinearSrgb(6504), cool = cctToLinearSrgb(10000);
    EXPECT_GT(warm[0], warm[2] * 2.0);   // incandescent: red well above blue
    EXPECT_GT(cool[2], cool[0]);         // north sky: blue above red
    (void)d65;
    // CIE illuminant A is a 2856 K blackbody: x = 0.44757, y = 0.40745 (CIE 15:2004 Table T.3); a 6500 K
    // blackbody sits at (0.3135, 0.3237), below D65 (0.3127, 0.3290), as the daylight locus lies above.
    auto xy = [](const Vec3& rgb) {
        const Vec3 XYZ = linearSrgbToXyz(rgb);
        const double sum = XYZ[0] + XYZ[1] + XYZ[2];
        return std::pair{XYZ[0] / sum, XYZ[1] / sum};
    };
    const auto [ax, ay] = xy(cctToLinearSrgb(2856));
    EXPECT_NEAR(ax, 0.44757, 1e-3);
    EXPECT_NEAR(ay, 0.40745, 1e-3);
    const auto [bx, by] = xy(cctToLinearSrgb(6500));
    EXPECT_NEAR(bx, 0.3135, 1e-3);
    EXPECT_NEAR(by, 0.3237, 1e-3);
}
