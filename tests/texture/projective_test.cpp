// The projection of the photos onto the master (pipeline/texture/projective.h) on a rendered set whose
// materials emit their texture (so a photo shows the albedo itself), with a different exposure gain per
// photo (+-15 %): held-out photos are compared with the projection seen from their cameras; levelling
// and the robust check are each compared with the same run without them.
#include "photo_set.h"
#include "meshes.h"
#include "testsupport.h"

#include "vitrine/colour.h"
#include "vitrine/pipeline/bake/master_rays.h"
#include "vitrine/pipeline/report/image_metrics.h"
#include "vitrine/pipeline/texture/projective.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace vitrine;
namespace tx = vitrine::pipeline::texture;

namespace {

const std::vector<int> kHeldOut = {1, 10, 19};

struct Scene {
    test::PhotoSet set;
    std::vector<tx::PhotoView> views; // every photo, held-out ones included
    std::unique_ptr<pipeline::bake::MasterRays> rays;
    size_t objectFaces = 0;
};

const Scene& scene() {
    static Scene s = [] {
        Scene sc;
        test::PhotoSetSpec spec;
        spec.width = 640, spec.height = 480;
        spec.ringElevationsDeg = {10.0, 35.0, 60.0};
        spec.photosPerRing = 8;
        spec.unlit = true, spec.toneCurve = false, spec.vignetting = 0, spec.gainJitter = 0.15;
        spec.noiseSigma = 0.003, spec.jpegQuality = 95;
        spec.textureFeatureScale = 8; // disks of 2.8 to 44 mm: photos of about 1 mm a pixel resolve them
        auto set = test::makePhotoSet(test::scratchDir("texture_projective"), spec);
        if (!set) {
            ADD_FAILURE() << set.message();
            return sc;
        }
        sc.set = std::move(*set);
        auto views = test::photoViews(sc.set);
        if (!views) {
            ADD_FAILURE() << views.message();
            return sc;
        }
        sc.views = std::move(*views);
        auto rays = pipeline::bake::MasterRays::build(sc.set.surface);
        if (!rays) ADD_FAILURE() << rays.message();
        else sc.rays = std::move(*rays);
        sc.objectFaces = sc.set.object.faces.size();
        return sc;
    }();
    return s;
}

tx::ProjectSettings heldOutSettings() {
    tx::ProjectSettings s;
    s.removeShading = false; // the emissive scene has no shading
    for (int i : kHeldOut) s.exclude.push_back(scene().set.cameras[size_t(i)].name);
    return s;
}

float encode(float v) { return float(colour::srgbEncode(std::clamp(double(v), 0.0, 1.0))); }

// The projection seen from camera `i` against its photo (divided by the photo's exposure gain), over the
// object's pixels that the projection colours. Also the mean CIEDE2000 against the true albedo there.
struct HeldOut {
    pipeline::report::ImageComparison photo, albedo;
    double logRatio = 0;      // mean log(projection / photo) of the luminance: an exposure bias
    double coverage = 0;      // object pixels coloured / object pixels
};
HeldOut compareHeldOut(const tx::ProjectedColour& proj, int i, int onlyLabel = -2) {
    const Scene& sc = scene();
    const auto& cam = sc.set.cameras[size_t(i)];
    const tx::PhotoView& v = sc.views[size_t(i)];
    ImageData a(cam.width, cam.height, 3, PixelType::U8), b(cam.width, cam.height, 3, PixelType::U8), t(cam.width, cam.height, 3, PixelType::U8);
    double logSum = 0;
    const glm::dvec3 C = cam.centre();
    size_t object = 0, coloured = 0;
    for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
            for (int ch = 0; ch < 3; ++ch) a.set(x, y, ch, ch == 1 ? 0.0f : 1.0f), b.set(x, y, ch, ch == 1 ? 0.0f : 1.0f), t.set(x, y, ch, ch == 1 ? 0.0f : 1.0f); // magenta background
            const glm::dvec3 d = glm::normalize(glm::transpose(cam.R) * glm::dvec3((x + 0.5 - cam.cx) / cam.fx, (y + 0.5 - cam.cy) / cam.fy, 1.0));
            const auto h = sc.rays->intersect(C, glm::vec3(d), 1e6f);
            if (!h.hit || h.prim >= sc.objectFaces) continue;
            if (onlyLabel > -2 && proj.faceLabels()[h.prim] != onlyLabel) continue;
            ++object;
            const auto c = proj.radianceAt(h.prim, h.u, h.v, C + double(h.t) * d);
            if (!c) continue;
            ++coloured;
            const std::uint8_t* p = v.srgb.data() + (size_t(y) * size_t(v.width) + size_t(x)) * 3;
            glm::vec3 photo;
            for (int ch = 0; ch < 3; ++ch) photo[ch] = float(colour::srgbDecode(p[ch] / 255.0)) / float(sc.set.gains[size_t(i)]);
            const glm::vec3 albedo = test::trueAlbedo(sc.set, h.prim, h.u, h.v);
            for (int ch = 0; ch < 3; ++ch) a.set(x, y, ch, encode(photo[ch])), b.set(x, y, ch, encode((*c)[ch])), t.set(x, y, ch, encode(albedo[ch]));
            auto lum = [](const glm::vec3& q) { return 0.2126 * q.r + 0.7152 * q.g + 0.0722 * q.b + 1e-3; };
            logSum += std::log(lum(*c) / lum(photo));
        }
    HeldOut out;
    auto cmp = pipeline::report::compareForeground(a, b);
    EXPECT_TRUE(cmp.ok()) << cmp.message();
    if (cmp) out.photo = *cmp;
    auto alb = pipeline::report::compareForeground(t, b);
    EXPECT_TRUE(alb.ok()) << alb.message();
    if (alb) out.albedo = *alb;
    out.logRatio = coloured ? logSum / double(coloured) : 0.0;
    out.coverage = object ? double(coloured) / double(object) : 0.0;
    return out;
}

} // namespace

void heldOutPhotosMatchTheProjection() {
    const Scene& sc = scene();
    ASSERT_FALSE(sc.views.empty());
    auto proj = tx::projectPhotos(sc.set.surface, sc.views, heldOutSettings());
    ASSERT_TRUE(proj.ok()) << proj.message();
    const auto& r = (*proj)->report();
    std::printf("projection: %zu views, %zu faces (%zu seen), %zu photos used, %zu rejected pairs, %zu seam edges, seam |dlog| %.4f -> %.4f, "
                "%.1f s (visibility %.1f, selection %.1f, levelling %.1f)\n",
                r.views, r.faces, r.facesSeen, r.labelsUsed, r.rejected, r.seamEdges, r.seamLogBefore, r.seamLogAfter, r.secondsTotal,
                r.secondsVisibility, r.secondsSelection, r.secondsLevelling);
    EXPECT_EQ(r.views, sc.views.size() - kHeldOut.size());
    EXPECT_GT(double(r.facesSeen), 0.85 * double(r.faces)); // the disc's rim and the object's underside are hidden
    EXPECT_LT(r.seamLogAfter, 0.5 * r.seamLogBefore); // levelling closes the seams' exposure steps
    for (int i : kHeldOut) {
        const HeldOut h = compareHeldOut(**proj, i);
        std::printf("held-out %s (gain %.3f): PSNR %.2f dB, mean dE00 %.3f, p95 %.3f over %zu pixels, coverage %.4f\n",
                    sc.set.cameras[size_t(i)].name.c_str(), sc.set.gains[size_t(i)], h.photo.psnrDb, h.photo.meanDeltaE00, h.photo.p95DeltaE00,
                    h.photo.pixels, h.coverage);
        EXPECT_GE(h.photo.psnrDb, 30.0);
        EXPECT_LE(h.photo.meanDeltaE00, 2.0);
        EXPECT_GE(h.coverage, 0.98);
    }
}

namespace {

double deltaE(const glm::vec3& a, const glm::vec3& b) {
    auto lab = [](const glm::vec3& c) {
        return colour::xyzToLab(colour::linearSrgbToXyz({double(c.r), double(c.g), double(c.b)}), colour::kWhiteD65);
    };
    return colour::deltaE2000(lab(a), lab(b));
}

} // namespace

// A highlight in every photo, each at another place on the object (as a lamp's reflection moves with the
// camera): the per-face consistency check and the per-point median keep it out of the projection; without
// them (outlierLog out of reach) it shows.
// (A function the held-out test calls, not a test of its own: ctest runs every test in its own process,
// and each would render the set again, 40 s in Release.)
void highlightsInSinglePhotosAreRejected() {
    const Scene& sc = scene();
    ASSERT_FALSE(sc.views.empty());
    auto views = sc.views;
    struct Spot {
        size_t view;
        glm::dvec2 centre;
    };
    std::vector<Spot> spots;
    const double sigma = 6.0;
    for (size_t i = 0; i < views.size(); ++i) {
        auto& v = views[i];
        // Where the highlight goes: a pseudo-random point near the object's image centre.
        const glm::dvec2 c(0.5 * v.width + 60.0 * std::sin(2.3 * double(i)), 0.45 * v.height + 40.0 * std::cos(1.7 * double(i)));
        spots.push_back({i, c});
        for (int y = std::max(0, int(c.y - 4 * sigma)); y < std::min(v.height, int(c.y + 4 * sigma)); ++y)
            for (int x = std::max(0, int(c.x - 4 * sigma)); x < std::min(v.width, int(c.x + 4 * sigma)); ++x) {
                const double r2 = (x + 0.5 - c.x) * (x + 0.5 - c.x) + (y + 0.5 - c.y) * (y + 0.5 - c.y);
                const double add = 0.8 * std::exp(-0.5 * r2 / (sigma * sigma));
                for (int ch = 0; ch < 3; ++ch) {
                    auto& p = v.srgb[(size_t(y) * size_t(v.width) + size_t(x)) * 3 + size_t(ch)];
                    p = std::uint8_t(std::lround(255.0 * colour::srgbEncode(std::min(1.0, colour::srgbDecode(p / 255.0) + add))));
                }
            }
    }
    tx::ProjectSettings on;
    on.removeShading = false; // the emissive scene has no shading
    auto clean = tx::projectPhotos(sc.set.surface, sc.views, on);
    auto robust = tx::projectPhotos(sc.set.surface, views, on);
    tx::ProjectSettings off = on;
    off.outlierLog = 1e3;
    auto naive = tx::projectPhotos(sc.set.surface, views, off);
    ASSERT_TRUE(clean.ok() && robust.ok() && naive.ok());
    // Compare at the surface points under each highlight's core (within 1.5 sigma).
    double sumRobust = 0, sumNaive = 0;
    size_t n = 0;
    for (const Spot& sp : spots) {
        const auto& cam = sc.set.cameras[sp.view];
        const glm::dvec3 C = cam.centre();
        for (int y = int(sp.centre.y - 1.5 * sigma); y <= int(sp.centre.y + 1.5 * sigma); ++y)
            for (int x = int(sp.centre.x - 1.5 * sigma); x <= int(sp.centre.x + 1.5 * sigma); ++x) {
                if ((x + 0.5 - sp.centre.x) * (x + 0.5 - sp.centre.x) + (y + 0.5 - sp.centre.y) * (y + 0.5 - sp.centre.y) > 2.25 * sigma * sigma) continue;
                const glm::dvec3 d = glm::normalize(glm::transpose(cam.R) * glm::dvec3((x + 0.5 - cam.cx) / cam.fx, (y + 0.5 - cam.cy) / cam.fy, 1.0));
                const auto h = sc.rays->intersect(C, glm::vec3(d), 1e6f);
                if (!h.hit || h.prim >= sc.objectFaces) continue;
                const glm::dvec3 p = C + double(h.t) * d;
                const auto a = (*clean)->at(h.prim, h.u, h.v, p), b = (*robust)->at(h.prim, h.u, h.v, p), c = (*naive)->at(h.prim, h.u, h.v, p);
                if (!a || !b || !c) continue;
                sumRobust += deltaE(*a, *b), sumNaive += deltaE(*a, *c), ++n;
            }
    }
    ASSERT_GT(n, 1000u);
    std::printf("under the highlights (%zu points): mean dE00 from the clean projection %.3f with the checks, %.3f without; %zu rejected pairs\n", n,
                sumRobust / double(n), sumNaive / double(n), (*robust)->report().rejected);
    // With the checks the points under a highlight take their colour from other photos than in the clean
    // run, whose cross-photo difference on this scene is about 2 dE00 (the held-out test); without them the
    // highlight shows (measured: 1.7 against 26.1).
    EXPECT_LE(sumRobust / double(n), 2.5);
    EXPECT_GT(sumNaive / double(n), 5.0 * sumRobust / double(n));
}

// On a small synthetic scene (no render): a sphere of 50 mm and two 64x48 views of it.
TEST(Projective, badInputIsRefused) {
    const pipeline::master::TriMesh sphere = test::icosphereMesh(50.0, 3);
    auto view = [](const std::string& name, double x) {
        tx::PhotoView v;
        v.name = name, v.width = 64, v.height = 48, v.fx = v.fy = 60, v.cx = 32, v.cy = 24;
        // At (x, 0, 400), looking along -Z with y down: rows are the camera's x, y, z axes in the world.
        v.R = glm::transpose(glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, -1)));
        v.t = -(v.R * glm::dvec3(x, 0, 400));
        v.srgb.assign(64 * 48 * 3, 128);
        return v;
    };
    const std::vector<tx::PhotoView> good = {view("a.jpg", 0), view("b.jpg", 60)};
    auto message = [&](const pipeline::master::TriMesh& m, std::vector<tx::PhotoView> v, tx::ProjectSettings s = {}) {
        auto r = tx::projectPhotos(m, std::move(v), s);
        return r.ok() ? std::string("(accepted)") : r.message();
    };
    EXPECT_EQ(message(sphere, good), "(accepted)"); // the baseline is good
    EXPECT_TRUE(test::contains(message(sphere, {}), "no photos to project")) << message(sphere, {});
    EXPECT_TRUE(test::contains(message({}, good), "no faces"));
    auto v = good;
    v[1].srgb.resize(10);
    EXPECT_TRUE(test::contains(message(sphere, v), "b.jpg: the image's size")) << message(sphere, v);
    v = good;
    v[0].fx = std::nan("");
    EXPECT_TRUE(test::contains(message(sphere, v), "focal length")) << message(sphere, v);
    // Cameras that look away from the model (turned half round about y): nothing to colour, said so.
    v = good;
    for (auto& x : v) {
        const glm::dvec3 C = x.centre();
        x.R = glm::transpose(glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1)));
        x.t = -(x.R * C);
    }
    EXPECT_TRUE(test::contains(message(sphere, v), "do not look at it")) << message(sphere, v);
    tx::ProjectSettings all;
    all.exclude = {"a.jpg", "b.jpg"};
    EXPECT_TRUE(test::contains(message(sphere, good, all), "all held out"));
    tx::ProjectSettings bad;
    bad.robustViews = 9;
    EXPECT_TRUE(test::contains(message(sphere, good, bad), "out of range"));
}

TEST(Projective, heldOutPhotosMatchTheProjectionAndHighlightsAreRejected) {
    heldOutPhotosMatchTheProjection();
    highlightsInSinglePhotosAreRejected();
}
