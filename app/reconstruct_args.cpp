// Photogrammetry options (reconstruct_args.h).
#include "reconstruct_args.h"

namespace vitrine::app {

namespace rc = pipeline::reconstruct;

std::vector<OptionSpec> reconstructOptions(const std::string& scaleOption) {
    return {{"--max-image-size"}, {"--max-features"}, {"--threads"}, {"--matcher"}, {"--sources"},
            {"--min-registered"}, {"--colmap"},       {"--markers"}, {scaleOption}};
}

std::string_view reconstructOptionsHelp() {
    return R"(EOF
cat /tmp/shared_help.txt >> app/reconstruct_args.cpp
cat >> app/reconstruct_args.cpp <<'EOF'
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
