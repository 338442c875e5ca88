// Photogrammetry options (reconstruct_args.h).
#include "reconstruct_args.h"

namespace vitrine::app {

namespace rc = pipeline::reconstruct;

std::vector<OptionSpec> reconstructOptions(const std::string& scaleOption) {
    return {{"--max-image-size"}, {"--max-features"}, {"--threads"}, {"--matcher"}, {"--sources"},
            {"--min-registered"}, {"--colmap"},       {"--markers"}, {scaleOption}};
}

std::string_view reconstructOptionsHelp() {
    return R"(  --max-image-size N             side of the undistorted images and depth maps, px (default 1000: the depth
                                 maps cost about 13 CPU-s per megapixel and source view, docs/mvs.md)
  --sources N                    source views per depth map (default 6)
  --max-features N               SIFT features per photo (default 4000; matching time grows with its square)
  --threads N                    COLMAP's worker threads (default -1: all cores)
  --matcher exhaustive|sequential  every pair of photos (default), or each with the next 10 in name
                                 order (photos taken in order around a turntable; much faster for many)
  --min-registered F             fail when fewer than this fraction of the photos register (default 0.75)
  --colmap PATH                  the COLMAP executable (default: colmap on PATH)
  --markers aruco:DICT[:SIZE_MM] the printed ArUco markers on the turntable: their dictionary (4X4_50,
                                 5X5_100, 6X6_250, ARUCO_ORIGINAL, ...) and the side of a marker's black
                                 square in mm (default aruco:4X4_50:40, the sheet in assets/markers/)
  --scale A:B=MM                 the measured distance between the centres of markers A and B, in mm; it
                                 sets the scale (the marker size, when given, is then only checked)
)";
}

Result<void> parseReconstructOptions(const ParsedArgs& a, rc::RunSettings& s, const std::string& scaleOption) {
    auto intOption = [&](const char* name, int lo, int hi, int* dst) -> Result<void> {
        if (auto v = a.get(name)) {
            auto n = parseInt(*v, name);
            if (!n) return n.error();
            if (*n < lo || *n > hi) return makeError(std::string(name) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
            *dst = *n;
        }
        return {};
    };
    if (auto r = intOption("--max-image-size", 256, 16384, &s.sparse.maxImageSize); !r) return r;
    if (auto r = intOption("--max-features", 500, 100000, &s.sparse.maxFeatures); !r) return r;
    if (auto r = intOption("--threads", -1, 1024, &s.sparse.colmap.threads); !r) return r;
    if (auto r = intOption("--sources", 1, 32, &s.dense.mvs.maxSourceViews); !r) return r;
    s.dense.selection.maxSourceViews = s.dense.mvs.maxSourceViews;
    if (s.sparse.colmap.threads == 0) return makeError("--threads must be -1 (all cores) or at least 1");
    if (auto v = a.get("--matcher")) {
        if (*v == "exhaustive") s.sparse.matcher = rc::Matcher::Exhaustive;
        else if (*v == "sequential") s.sparse.matcher = rc::Matcher::Sequential;
        else return makeError("--matcher must be exhaustive or sequential");
    }
    if (auto v = a.get("--min-registered")) {
        auto x = parseNumber(*v, "--min-registered");
        if (!x) return x.error();
        if (!(*x >= 0 && *x <= 1)) return makeError("--min-registered must be in [0, 1]");
        s.sparse.minRegisteredFraction = *x;
    }
    if (auto v = a.get("--colmap")) s.sparse.colmap.binary = *v;
    if (auto v = a.get("--markers")) {
        auto spec = rc::parseMarkerSpec(*v);
        if (!spec) return spec.error();
        s.markers.spec = *spec;
    }
    if (auto v = a.get(scaleOption)) {
        auto d = rc::parseKnownDistance(*v);
        if (!d) return d.error();
        s.markers.distance = *d;
    }
    if (!(s.markers.spec.sizeMm > 0) && !s.markers.distance)
        return makeError("--markers " + s.markers.spec.dictionary + " without a size needs " + scaleOption + " A:B=MM (or give the size: aruco:" +
                         s.markers.spec.dictionary + ":SIZE_MM)");
    return {};
}

} // namespace vitrine::app
