// The master stage's options (master_args.h).
#include "master_args.h"

#include "vitrine/mesh_readers.h"

#include <type_traits>

namespace vitrine::app {
namespace {

// "A:B=MM", the shape `vitrine reconstruct --scale` takes for two ArUco ids, with A and B points or vertex
// ids; "A;B;MM", the form this option had first, is still read.
Result<pipeline::master::MarkerPair> parseMarker(const std::string& text, double unitToMm) {
    std::vector<std::string> parts;
    if (const size_t eq = text.rfind('='); eq != std::string::npos) {
        parts = split(text.substr(0, eq), ':');
        parts.push_back(text.substr(eq + 1));
    } else {
        parts = split(text, ';');
    }
    if (parts.size() != 3) return makeError("--scale '" + text + "': expected A:B=MM, A and B points x,y,z or vertex ids vN");
    pipeline::master::MarkerPair m;
    for (int k = 0; k < 2; ++k) {
        const std::string& p = parts[k];
        if (!p.empty() && p[0] == 'v') {
            auto id = parseInt(p.substr(1), "--scale vertex id");
            if (!id) return id.error();
            if (*id < 0) return makeError("--scale: vertex id must be >= 0");
            (k == 0 ? m.vertexA : m.vertexB) = std::uint32_t(*id);
        } else {
            auto v = parseNumberList(p, "--scale point", 3);
            if (!v) return v.error();
            (k == 0 ? m.a : m.b) = glm::dvec3((*v)[0], (*v)[1], (*v)[2]) * unitToMm;
        }
    }
    if (m.vertexA.has_value() != m.vertexB.has_value()) return makeError("--scale '" + text + "': give two points or two vertex ids");
    auto d = parseNumber(parts[2], "--scale distance");
    if (!d) return d.error();
    if (!(*d > 0)) return makeError("--scale '" + text + "': the known distance must be positive");
    m.knownMm = *d;
    return m;
}

} // namespace

const std::vector<OptionSpec>& masterOptions() {
    static const std::vector<OptionSpec> spec{
        {"--units"}, {"--scale", true, true}, {"--targets"}, {"--target-points"}, {"--reference"},
        {"--edge"}, {"--min-edge"}, {"--max-edge"}, {"--uniform", false}, {"--max-distance"}, {"--iterations"},
        {"--feature-angle"}, {"--no-remesh", false}, {"--max-hole-edges"}, {"--floater-fraction"},
    };
    return spec;
}

std::string_view masterOptionsHelp() {
    return R"(  --units mm|cm|m|in      unit of a PLY/OBJ/STL scan (default mm; glTF is always metres). Without
                          it, a scan under 1 mm or over 20 m across is refused with the likely unit;
                          with it, that is only a warning
  --scale A:B=MM          a marker pair and its known distance in mm (repeatable). A and B are
                          points x,y,z (in the scan's units) or vertex ids vN; e.g.
                          --scale 0,0,0:100,0,0=99.5 or --scale v12:v4077=210 ("A;B;MM" is read too)
  --targets FILE          coded targets' reference positions, "id x y z" per line, mm
  --target-points FILE    the same ids measured on the scan, "id x y z" (scan units)
                          (the pair is solved as a similarity, Umeyama 1991; residual per target)
  --reference MESH        refine the alignment by point-to-plane ICP against this mesh (mm; glTF m)
  --edge MM               target edge length (default: the classification's, the scan's mean edge)
  --min-edge MM / --max-edge MM
                          bounds of the curvature-adaptive edge length (default edge/4 and edge)
  --uniform               uniform edge length (no curvature adaptation)
  --max-distance MM       bound on the distance to the scan (default: the classification's,
                          min(0.05 mm, diagonal/4000)); 0 disables the bound
  --iterations N          remeshing iterations, 0-100 (default 5)
  --feature-angle DEG     dihedral angle of sharp features (default 45)
  --no-remesh             repair, scale and classify only
  --max-hole-edges N      fill holes up to N boundary edges, at most 10000000 (default 200)
  --floater-fraction F    remove components smaller than F x the bounding-box diagonal (default 0.05)
)";
}

Result<pipeline::master::MasterSettings> parseMasterSettings(const ParsedArgs& a) {
    pipeline::master::MasterSettings s;
    s.remesh.maxDistance = -1; // from the classification unless given
    if (auto u = a.get("--units")) {
        auto mm = unitToMm(*u);
        if (!mm) return makeError("--units: " + mm.message());
        s.read.unitToMm = *mm;
        s.unitsExplicit = true; // the operator named the unit: an implausible size only warns (units_check.h)
    }
    // Every value is range-checked here: a double outside an integer's range is undefined behaviour
    // when converted (vitrine/checked.h), and --edge 1e-9 is refused by remesh() from the scan's area.
    constexpr double kMaxLengthMm = 1e6; // 1 km: no artefact is larger
    std::string error;
    auto number = [&](const char* name, double& out, double lo, double hi) -> bool {
        if (auto v = a.get(name)) {
            auto x = parseNumber(*v, name, lo, hi);
            if (!x) { error = x.message(); return false; }
            out = *x;
        }
        return true;
    };
    auto integer = [&](const char* name, auto& out, int lo, int hi) -> bool {
        if (auto v = a.get(name)) {
            auto x = parseInt(*v, name, lo, hi);
            if (!x) { error = x.message(); return false; }
            out = std::remove_reference_t<decltype(out)>(*x);
        }
        return true;
    };
    if (!number("--edge", s.remesh.targetEdge, 0, kMaxLengthMm) || !number("--min-edge", s.remesh.minEdge, 0, kMaxLengthMm) ||
        !number("--max-edge", s.remesh.maxEdge, 0, kMaxLengthMm) || !number("--max-distance", s.remesh.maxDistance, 0, kMaxLengthMm) ||
        !integer("--iterations", s.remesh.iterations, 0, 100) || !number("--feature-angle", s.remesh.featureAngleDeg, 0, 180) ||
        !integer("--max-hole-edges", s.repair.maxHoleEdges, 0, 10'000'000) ||
        !number("--floater-fraction", s.repair.floaterFraction, 0, 1))
        return makeError(error);
    if (a.has("--edge") && !(s.remesh.targetEdge > 0)) return makeError("--edge must be > 0 mm");
    s.remesh.adaptive = !a.has("--uniform");
    s.remeshEnabled = !a.has("--no-remesh");
    for (const auto& text : a.all("--scale")) {
        auto m = parseMarker(text, s.read.unitToMm);
        if (!m) return makeError(m.message());
        s.scale.markers.push_back(*m);
    }
    if (a.has("--targets") != a.has("--target-points")) return makeError("--targets and --target-points go together");
    if (auto t = a.get("--targets")) {
        auto ref = pipeline::master::readTargets(*t);
        if (!ref) return makeError(ref.message());
        auto pts = pipeline::master::readTargets(*a.get("--target-points"));
        if (!pts) return makeError(pts.message());
        for (auto& p : *pts) p.p *= s.read.unitToMm;
        s.scale.targets = *ref;
        s.scale.meshTargets = *pts;
    }
    if (auto r = a.get("--reference")) s.referencePath = *r;

    return s;
}

} // namespace vitrine::app
