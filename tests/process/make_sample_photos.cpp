// make_sample_photos DIR [--size WxH] [--per-ring N] [--rings E1,E2,...]: the bundled sample's photographs
// (assets/turntable/, scripts/make-sample-photos.sh). The photo set of the tests (tests/reconstruct/photo_set.h:
// Vitrine's own procedural bumpy, textured object on a speckled turntable with the default marker sheet's
// ArUco markers, rendered by Vitrine's renderer and degraded like a phone photo) plus one ColorChecker shot
// (chart_shot.h), so that `vitrine process DIR` has everything a museum operator would bring: views all
// round, markers for the scale, a chart for the colour. Not part of the `vitrine` binary: it is built from
// the tests' generators, whose truth the sample does not need.
#include "chart_shot.h"
#include "photo_set.h"

#include "vitrine/pipeline/colour/reference.h"
#include "vitrine/pipeline/reconstruct/markers.h"

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using namespace vitrine;

Result<void> writeJpeg(const fs::path& path, const ImageData& img, int quality) {
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) return makeError(path.string() + ": OpenImageIO has no JPEG writer");
    OIIO::ImageSpec spec(img.width, img.height, img.channels, OIIO::TypeDesc::UINT8);
    spec.attribute("Compression", "jpeg:" + std::to_string(quality));
    if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, img.bytes.data()) || !out->close())
        return makeError(path.string() + ": cannot write the JPEG: " + out->geterror());
    return {};
}

int usage(const char* why) {
    std::fprintf(stderr, "make_sample_photos: %s\nusage: make_sample_photos DIR [--size WxH] [--per-ring N] [--rings E1,E2,...]\n", why);
    return 2;
}

} // namespace

int main(int argc, char** argv) {
    if (argc < 2 || argv[1][0] == '-') return usage("the output folder is missing");
    const fs::path dir = argv[1];
    test::PhotoSetSpec spec;
    // The sample's defaults (assets/turntable/README.md says why these): scripts/sample.sh must finish in about
    // five minutes on two cores with `vitrine process`'s own defaults.
    spec.width = 480, spec.height = 360;
    spec.photosPerRing = 8;
    spec.markerSizeMm = pipeline::reconstruct::kDefaultMarkerSizeMm; // the printed sheet's (assets/markers/sheet.svg)
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (i + 1 >= argc) return usage((a + " needs a value").c_str());
        const std::string v = argv[++i];
        if (a == "--size") {
            if (std::sscanf(v.c_str(), "%dx%d", &spec.width, &spec.height) != 2 || spec.width < 64 || spec.height < 64)
                return usage("--size must be WxH, at least 64x64");
        } else if (a == "--per-ring") {
            spec.photosPerRing = std::atoi(v.c_str());
            if (spec.photosPerRing < 3) return usage("--per-ring must be at least 3");
        } else if (a == "--rings") {
            spec.ringElevationsDeg.clear();
            std::stringstream ss(v);
            for (std::string e; std::getline(ss, e, ',');) spec.ringElevationsDeg.push_back(std::atof(e.c_str()));
            if (spec.ringElevationsDeg.empty()) return usage("--rings needs at least one elevation");
        } else {
            return usage(("unknown option " + a).c_str());
        }
    }
    // Only a new or empty folder: the script clears the old photos itself, and this never overwrites a
    // folder of someone's real photographs.
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_empty(dir, ec)) {
        std::fprintf(stderr, "make_sample_photos: %s is not empty; give a new or empty folder\n", dir.string().c_str());
        return 2;
    }
    auto set = test::makePhotoSet(dir, spec);
    if (!set) {
        std::fprintf(stderr, "make_sample_photos: %s\n", set.message().c_str());
        return 1;
    }
    auto ref = pipeline::colour::loadReference(pipeline::colour::ReferenceSet::XRite2014); // the built-in data/colour copy
    if (!ref) {
        std::fprintf(stderr, "make_sample_photos: %s\n", ref.message().c_str());
        return 1;
    }
    const fs::path chart = dir / "chart.jpg";
    if (auto w = writeJpeg(chart, test::chartShot(ref->labD50, spec.width, spec.height), spec.jpegQuality); !w) {
        std::fprintf(stderr, "make_sample_photos: %s\n", w.message().c_str());
        return 1;
    }
    std::printf("%zu photos of %dx%d (%zu rings of %d) and %s written to %s; the object is %.1f mm across (diagonal)\n", set->photos.size(),
                spec.width, spec.height, spec.ringElevationsDeg.size(), spec.photosPerRing, chart.filename().string().c_str(),
                dir.string().c_str(), set->objectSizeMm);
    return 0;
}
