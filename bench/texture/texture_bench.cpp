// texture_bench [--photos N] [--width W --height H] [--size S] [--faces F]: renders a turntable set of N
// photos (default 40 of 1416x1062, 1.5 MP) with known cameras, projects them onto the true surface as
// the master (pipeline/texture), and bakes a decimated level's S x S atlas (default 2048) once with the
// projection as its diffuse source and once from vertex colours. Prints each stage's seconds and the
// ratio of the photo bake to the vertex-colour bake.
#include "photo_set.h"

#include "vitrine/image.h"
#include "vitrine/pipeline/derive/decimate.h"
#include "vitrine/pipeline/package/textured_lod.h"
#include "vitrine/pipeline/texture/projective.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

using namespace vitrine;
namespace tx = vitrine::pipeline::texture;
using Clock = std::chrono::steady_clock;

static double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int main(int argc, char** argv) {
    int photos = 40, width = 1416, height = 1062, size = 2048;
    size_t faces = 20000;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&] {
            if (i + 1 >= argc) std::fprintf(stderr, "%s needs a value\n", a.c_str()), std::exit(2);
            return std::atoi(argv[++i]);
        };
        if (a == "--photos") photos = next();
        else if (a == "--width") width = next();
        else if (a == "--height") height = next();
        else if (a == "--size") size = next();
        else if (a == "--faces") faces = size_t(next());
        else return std::fprintf(stderr, "unknown option %s\n", a.c_str()), 2;
    }
    test::PhotoSetSpec spec;
    spec.width = width, spec.height = height;
    spec.ringElevationsDeg = {15.0, 45.0};
    spec.photosPerRing = (photos + 1) / 2;
    spec.unlit = true, spec.toneCurve = false, spec.vignetting = 0, spec.gainJitter = 0.15, spec.textureFeatureScale = 2;
    const auto dir = std::filesystem::temp_directory_path() / "vitrine_texture_bench";
    auto t = Clock::now();
    auto set = test::makePhotoSet(dir, spec);
    if (!set) return std::fprintf(stderr, "%s\n", set.message().c_str()), 1;
    std::printf("rendered %zu photos of %dx%d (%.2f MP) in %.1f s\n", set->photos.size(), width, height, width * height / 1e6, since(t));
    auto loaded = test::photoViews(*set);
    if (!loaded) return std::fprintf(stderr, "%s\n", loaded.message().c_str()), 1;
    std::vector<tx::PhotoView> views(loaded->begin(), loaded->begin() + std::min<std::ptrdiff_t>(photos, std::ptrdiff_t(loaded->size())));
    const auto& master = set->surface;
    t = Clock::now();
    auto proj = tx::projectPhotos(master, views);
    if (!proj) return std::fprintf(stderr, "%s\n", proj.message().c_str()), 1;
    const double tProject = since(t);
    const auto& r = (*proj)->report();
    std::printf("projection onto the master (%zu faces) from %zu photos: %.2f s (visibility and candidates %.2f, selection %.2f, levelling %.2f)\n",
                master.faces.size(), r.views, tProject, r.secondsVisibility, r.secondsSelection, r.secondsLevelling);
    pipeline::derive::DecimateSettings ds;
    ds.targetTriangles = faces;
    auto lod = pipeline::derive::decimate(master, ds);
    if (!lod) return std::fprintf(stderr, "%s\n", lod.message().c_str()), 1;
    pipeline::package::TexturedLodSettings ls;
    ls.size = size;
    const auto out = dir / "package";
    std::filesystem::create_directories(out);
    t = Clock::now();
    auto plain = pipeline::package::bakeTexturedLod(master, *lod, "plain", out, ls);
    if (!plain) return std::fprintf(stderr, "%s\n", plain.message().c_str()), 1;
    const double tPlain = since(t);
    ls.bake.colour = *proj;
    t = Clock::now();
    auto photo = pipeline::package::bakeTexturedLod(master, *lod, "photo", out, ls);
    if (!photo) return std::fprintf(stderr, "%s\n", photo.message().c_str()), 1;
    const double tPhoto = since(t);
    std::printf("bake of a %zu-triangle level at %d^2 (atlas, five maps, mips, files): from vertex colours %.2f s, from the photos %.2f s\n",
                lod->faces.size(), size, tPlain, tPhoto);
    std::printf("texturing from the photos, projection + bake: %.2f s; ratio to the vertex-colour bake %.2f\n", tProject + tPhoto,
                (tProject + tPhoto) / tPlain);
    return 0;
}
