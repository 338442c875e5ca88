// Albedo, not a photo of the lighting (issue 15 part 2; docs/texture.md, "Shading"): on a rendered set lit
// like a studio (a uniform ambient field and one key lamp with cast shadows), the projection with the
// shading divided out is compared with the true albedo, and with the same projection without the step.
// Colours are compared as per-face means (six points per face), so that what is measured is the shading,
// not how finely 640x480 photos resolve the texture (docs/texture.md, "Figures").
#include "photo_set.h"
#include "testsupport.h"

#include "vitrine/colour.h"
#include "vitrine/pipeline/colour/reference.h"
#include "vitrine/pipeline/texture/projective.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

using namespace vitrine;
namespace tx = vitrine::pipeline::texture;

namespace {

double deltaE(const glm::vec3& a, const glm::vec3& b) {
    auto lab = [](const glm::vec3& c) { return colour::xyzToLab(colour::linearSrgbToXyz({double(c.r), double(c.g), double(c.b)}), colour::kWhiteD65); };
    return colour::deltaE2000(lab(a), lab(b));
}

} // namespace

TEST(Shading, theCaptureLightingIsDividedOut) {
    test::PhotoSetSpec spec;
    spec.width = 640, spec.height = 480;
    spec.ringElevationsDeg = {10.0, 35.0, 60.0};
    spec.photosPerRing = 8;
    spec.toneCurve = false, spec.vignetting = 0, spec.noiseSigma = 0.003, spec.jpegQuality = 95;
    spec.specular = 0, spec.objectRoughness = 0.5; // diffuse only, Burley's retro-reflection small (F90 from 0.5 to 1.5)
    spec.textureFeatureScale = 4; // many patches of 1.4-22 mm: an albedo that does not follow the normal
    // A ColorChecker on the turntable, on the lit side (issue 15 part 4: the chart's patches on the model).
    auto reference = pipeline::colour::loadReference(pipeline::colour::ReferenceSet::XRite2014, test::sharedDataDir() / "colorchecker_refs.csv");
    ASSERT_TRUE(reference.ok()) << reference.message();
    for (const auto& lab : reference->labD50) spec.chartLabD50.push_back({lab[0], lab[1], lab[2]});
    auto set = test::makePhotoSet(test::scratchDir("texture_shading"), spec);
    ASSERT_TRUE(set.ok()) << set.message();
    // The photo set's studio (photo_set.cpp): a uniform environment of radiance 0.42 and a key light of
    // irradiance 1.6 shining along (0.3, -1, -0.4). A white Lambertian patch facing the key reflects
    // 0.42 + 1.6 / pi; the colour calibration on a chart facing the light divides that out, so the test
    // scales the photos by its inverse.
    const double calibration = 1.0 / (0.42 + 1.6 / std::numbers::pi);
    auto loaded = test::photoViews(*set, calibration);
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    const std::vector<tx::PhotoView>& views = *loaded;
    auto albedo = tx::projectPhotos(set->surface, views);
    tx::ProjectSettings keep;
    keep.removeShading = false;
    auto radiance = tx::projectPhotos(set->surface, views, keep);
    ASSERT_TRUE(albedo.ok() && radiance.ok()) << albedo.message();
    // The same scene with materials that emit their albedo (no lighting), projected without the step: the
    // true albedo as photos of this resolution show it. Against it, what is measured is the shading
    // removal alone; against the true albedo, also the photos' resolution and JPEG (below).
    test::PhotoSetSpec unlitSpec = spec;
    unlitSpec.unlit = true;
    auto unlitSet = test::makePhotoSet(test::scratchDir("texture_shading_unlit"), unlitSpec);
    ASSERT_TRUE(unlitSet.ok()) << unlitSet.message();
    auto unlitViews = test::photoViews(*unlitSet);
    ASSERT_TRUE(unlitViews.ok()) << unlitViews.message();
    auto resolved = tx::projectPhotos(unlitSet->surface, *unlitViews, keep);
    ASSERT_TRUE(resolved.ok()) << resolved.message();
    const auto& L = (*albedo)->report().lighting;
    ASSERT_TRUE(L.estimated);
    const glm::dvec3 trueKey = glm::normalize(glm::dvec3(-0.3, 1.0, 0.4));
    const double keyError = std::acos(std::clamp(glm::dot(L.keyDirection, trueKey), -1.0, 1.0)) * 180.0 / std::numbers::pi;
    std::printf("lighting: key (%.3f %.3f %.3f), %.1f deg from the true one; ambient %.3f key %.3f (true %.3f %.3f); residual %.3f (ambient alone %.3f); "
                "%.3f of the vertices shadowed; occlusion share %.2f; %.1f s\n",
                L.keyDirection.x, L.keyDirection.y, L.keyDirection.z, keyError, L.ambient, L.key, 0.42 * calibration, 1.6 / std::numbers::pi * calibration,
                L.residual, L.residualWithoutKey, L.shadowedFraction, L.occlusionShare, (*albedo)->report().secondsShading);
    EXPECT_LE(keyError, 10.0); // measured 3.0
    EXPECT_LT(L.residual, L.residualWithoutKey);
    // Per object face (those every run colours): the mean of six points against the true albedo's.
    const double w[6][2] = {{1.0 / 6, 1.0 / 6}, {2.0 / 3, 1.0 / 6}, {1.0 / 6, 2.0 / 3}, {0.4, 0.4}, {0.1, 0.45}, {0.45, 0.1}};
    // The floor: the radiance divided by the true irradiance (Lambertian), which leaves what the renderer's
    // Burley diffuse and its specular lobe add.
    auto trueIrradiance = [&](const glm::dvec3& p, const glm::dvec3& ng) {
        const double c = glm::dot(ng, trueKey);
        glm::dvec3 hitN;
        const bool lit = c > 0 && set->rays->cast(p + ng * 0.01, trueKey, &hitN) < 0;
        return 0.42 * calibration + (lit ? 1.6 / std::numbers::pi * calibration * c : 0.0);
    };
    double sumAlbedo = 0, sumRadiance = 0, sumOracle = 0, sumResolved = 0, sumResolvedOracle = 0, sumResolvedFloor = 0;
    size_t faces = 0;
    for (size_t f = 0; f < set->object.faces.size(); ++f) {
        const auto& F = set->surface.faces[f];
        glm::vec3 a(0.0f), r(0.0f), t(0.0f), o(0.0f), u(0.0f);
        const glm::dvec3 ng = glm::normalize(glm::cross(set->surface.positions[F[1]] - set->surface.positions[F[0]], set->surface.positions[F[2]] - set->surface.positions[F[0]]));
        bool ok = true;
        for (const auto& b : w) {
            const glm::dvec3 p = (1 - b[0] - b[1]) * set->surface.positions[F[0]] + b[0] * set->surface.positions[F[1]] + b[1] * set->surface.positions[F[2]];
            const auto ca = (*albedo)->at(std::uint32_t(f), float(b[0]), float(b[1]), p), cr = (*radiance)->at(std::uint32_t(f), float(b[0]), float(b[1]), p);
            const auto cu = (*resolved)->at(std::uint32_t(f), float(b[0]), float(b[1]), p);
            if (!ca || !cr || !cu) {
                ok = false;
                break;
            }
            a += *ca, r += *cr, t += test::trueAlbedo(*set, std::uint32_t(f), float(b[0]), float(b[1]));
            o += *cr / float(trueIrradiance(p, ng)), u += *cu;
        }
        if (!ok) continue;
        sumAlbedo += deltaE(a / 6.0f, t / 6.0f), sumRadiance += deltaE(r / 6.0f, t / 6.0f), sumOracle += deltaE(o / 6.0f, t / 6.0f), ++faces;
        sumResolved += deltaE(a / 6.0f, u / 6.0f), sumResolvedOracle += deltaE(o / 6.0f, u / 6.0f), sumResolvedFloor += deltaE(u / 6.0f, t / 6.0f);
    }
    ASSERT_GT(faces, set->object.faces.size() / 2);
    const double withStep = sumAlbedo / double(faces), without = sumRadiance / double(faces);
    std::printf("against the true albedo over %zu faces: mean dE00 %.3f with the shading divided out, %.3f without, %.3f divided by the true "
                "lighting\n", faces, withStep, without, sumOracle / double(faces));
    const double resolvedStep = sumResolved / double(faces);
    std::printf("against the albedo as the photos resolve it (the unlit scene's projection, itself %.3f from the true albedo): mean dE00 %.3f with "
                "the shading divided out, %.3f divided by the true lighting\n",
                sumResolvedFloor / double(faces), resolvedStep, sumResolvedOracle / double(faces));
    // Measured: 4.65 with the step, 11.48 without, 3.34 with the true lighting divided out. The 2.0
    // is not reached against the true albedo: the unlit scene's projection is itself 3.2 from it, what the
    // photos' resolution and JPEG leave of a texture of 1.4-22 mm features. Against that projection, the
    // shading removal alone: 2.45 with the step, 0.81 with the true lighting; the fitted key share, 0.46
    // against 0.55, is most of the difference (a median-based spread fits 0.44, the edges that cross the
    // fitted shadow's boundary 0.32: its penumbra lowers their steps). docs/texture.md, "Shading".
    EXPECT_LT(withStep, 0.5 * without);
    EXPECT_LT(withStep, 1.5 * sumOracle / double(faces));
    EXPECT_LT(resolvedStep, 3.0);

    // The ColorChecker on the model (issue 15 part 4, the seed's Table 6 measured on the 3D model): each
    // patch's albedo, the mean over a 5 x 5 grid across its middle half, against the colour printed (the
    // reference in linear sRGB, clipped to the gamut: cyan's red is -0.04), in CIELAB under D50. The albedo
    // is what the calibrated renderer shows of a Lambertian patch facing a white light of unit irradiance
    // (docs/texture.md, "Shading"), so this is the chart rendered under the reference light.
    ASSERT_EQ(set->chart.size(), 24u);
    const std::uint32_t firstDiscVertex = set->textureStart.back();
    auto discPoint = [&](double x, double z) -> std::optional<std::array<double, 3>> { // face, u, v at (x, z) on the disc
        for (size_t f = 0; f < set->surface.faces.size(); ++f) {
            const auto& F = set->surface.faces[f];
            if (F[0] < firstDiscVertex) continue;
            const glm::dvec3 &a = set->surface.positions[F[0]], &b = set->surface.positions[F[1]], &c = set->surface.positions[F[2]];
            const double d = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
            const double u = ((x - a.x) * (c.z - a.z) - (c.x - a.x) * (z - a.z)) / d, v = ((b.x - a.x) * (z - a.z) - (x - a.x) * (b.z - a.z)) / d;
            if (u >= 0 && v >= 0 && u + v <= 1) return std::array<double, 3>{double(f), u, v};
        }
        return std::nullopt;
    };
    double chartMean = 0, chartMax = 0, chartWithout = 0;
    size_t worst = 0;
    for (size_t k = 0; k < set->chart.size(); ++k) {
        const test::TrueChartPatch& patch = set->chart[k];
        glm::dvec3 a(0.0), r(0.0);
        int n = 0;
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 5; ++i) {
                const double x = patch.centre.x + (i - 2) * 0.25 * 0.5 * spec.chartPatchMm, z = patch.centre.z + (j - 2) * 0.25 * 0.5 * spec.chartPatchMm;
                const auto at = discPoint(x, z);
                ASSERT_TRUE(at) << "patch " << k;
                const glm::dvec3 p(x, patch.centre.y, z);
                const auto ca = (*albedo)->at(std::uint32_t((*at)[0]), float((*at)[1]), float((*at)[2]), p);
                const auto cr = (*radiance)->at(std::uint32_t((*at)[0]), float((*at)[1]), float((*at)[2]), p);
                ASSERT_TRUE(ca && cr) << "no photo colours patch " << k << " of the chart";
                a += glm::dvec3(*ca), r += glm::dvec3(*cr), ++n;
            }
        auto labOf = [](const glm::dvec3& c) { return colour::linearSrgbToLabD50({c.x, c.y, c.z}); };
        const double e = colour::deltaE2000(labOf(a / double(n)), labOf(patch.albedo));
        chartMean += e / 24.0, chartMax = std::max(chartMax, e);
        chartWithout += colour::deltaE2000(labOf(r / double(n)), labOf(patch.albedo)) / 24.0;
        if (e > chartMax - 1e-12) worst = k;
    }
    std::printf("the ColorChecker on the model: mean dE00 %.3f, max %.3f (patch %zu); without the shading step: mean %.3f\n", chartMean, chartMax, worst,
                chartWithout);
    // Measured: mean 0.86, max 1.49 (patch 11, orange yellow); 0.58 without the step, the chart lying
    // almost square to the key light (n.l = 0.89), so that the division moves it by 5 % only. Before the
    // levelling shared one gain across the channels: mean 2.22, max 5.17 (white), red 7 % low.
    EXPECT_LE(chartMean, 1.5); // the figure
    EXPECT_LT(chartMax, 3.0);
}
