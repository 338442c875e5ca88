// Albedo, not a photo of the lighting (issue 15 part 2; docs/texture.md, "Shading"): on a rendered set lit
// like a studio (a uniform ambient field and one key lamp with cast shadows), the projection with the
// shading divided out is compared with the true albedo, and with the same projection without the step.
// Colours are compared as per-face means (six points per face), so that what is measured is the shading,
// not how finely 640x480 photos resolve the texture (docs/texture.md, "Figures").
#include "photo_set.h"
#include "testsupport.h"

#include "vitrine/colour.h"
#include "vitrine/pipeline/texture/projective.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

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
    double sumAlbedo = 0, sumRadiance = 0, sumOracle = 0;
    size_t faces = 0;
    for (size_t f = 0; f < set->object.faces.size(); ++f) {
        const auto& F = set->surface.faces[f];
        glm::vec3 a(0.0f), r(0.0f), t(0.0f), o(0.0f);
        const glm::dvec3 ng = glm::normalize(glm::cross(set->surface.positions[F[1]] - set->surface.positions[F[0]], set->surface.positions[F[2]] - set->surface.positions[F[0]]));
        bool ok = true;
        for (const auto& b : w) {
            const glm::dvec3 p = (1 - b[0] - b[1]) * set->surface.positions[F[0]] + b[0] * set->surface.positions[F[1]] + b[1] * set->surface.positions[F[2]];
            const auto ca = (*albedo)->at(std::uint32_t(f), float(b[0]), float(b[1]), p), cr = (*radiance)->at(std::uint32_t(f), float(b[0]), float(b[1]), p);
            if (!ca || !cr) {
                ok = false;
                break;
            }
            a += *ca, r += *cr, t += test::trueAlbedo(*set, std::uint32_t(f), float(b[0]), float(b[1]));
            o += *cr / float(trueIrradiance(p, ng));
        }
        if (!ok) continue;
        sumAlbedo += deltaE(a / 6.0f, t / 6.0f), sumRadiance += deltaE(r / 6.0f, t / 6.0f), sumOracle += deltaE(o / 6.0f, t / 6.0f), ++faces;
    }
    ASSERT_GT(faces, set->object.faces.size() / 2);
    const double withStep = sumAlbedo / double(faces), without = sumRadiance / double(faces);
    std::printf("against the true albedo over %zu faces: mean dE00 %.3f with the shading divided out, %.3f without, %.3f divided by the true "
                "lighting\n", faces, withStep, without, sumOracle / double(faces));
    // Measured: 4.32 with the step, 11.49 without, 3.41 with the true lighting divided out. The 2.0
    // is not reached on this scene: even the true Lambertian irradiance leaves 3.4, what the renderer's
    // Burley diffuse, its shadow maps and the photos' resolution add (docs/texture.md, "Shading").
    EXPECT_LT(withStep, 0.5 * without);
    EXPECT_LT(withStep, 1.5 * sumOracle / double(faces));
}
