// `vitrine derive MASTER --out DIR [--lod mid:N,low:N] [--method decimate|quad]`: the derived models
// (pipeline/derive/derive.h).
#include "args.h"
#include "command.h"
#include "lod_args.h"

#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/pipeline/derive/derive.h"

#include <algorithm>
#include <cstdio>

namespace vitrine::app {
namespace {

constexpr std::string_view kUsage = R"(usage: vitrine derive MASTER --out DIR [options]

Derives light models from a master (.glb .gltf .ply .obj .stl) by quadric-error decimation (Garland &
Heckbert 1997; boundaries, sharp edges and colour seams kept, no flipped faces, no non-manifold
edges, spine tips locked) and measures each against the master (as `vitrine compare`).
Writes DIR/derived/NAME.glb and DIR/derived/NAME_deviation.glb (the same surface subdivided to about
the master's density, deviation as COLOR_0) per level, and
a "derived" section in DIR/report.json (kept otherwise as it was) or, without one, DIR/derived/report.json.

  --out DIR             output folder (usually the master's)
  --lod NAME:N,...      levels and triangle budgets (default mid,low: the master report's
                        recommendations, else 10 % and 1 % of the master's triangles); N may be
                        omitted for mid, low and quad ("mid,low:5000,quad"); the level named quad
                        is quad-dominant whatever --method says (default: as many faces as low's
                        default triangles)
  --method decimate|quad  quad: quad-dominant remeshing (Instant Field-Aligned Meshes, Jakob et al.
                        2015); N counts faces; also writes DIR/derived/NAME.obj with the quads
  --feature-angle DEG   dihedral angle of sharp edges (default 60)
  --curvature-weight W  quad only: extra pull of the orientation field towards principal curvature,
                        0 to 2 (default 0: the extrinsic smoothing alone follows curvature; docs/quad.md)
  --samples N           deviation samples per surface (default 200000)
  --range MM            deviation colour map range, common to every level (default 2 sigma of the level
                        with the largest sigma, so that the levels' maps compare by eye)
  --units mm|cm|m|in    unit of a PLY/OBJ/STL master (default mm)

Exit codes: 0 written, 1 written but a budget could not be reached, 2 bad arguments or input.
)";

int run(std::span<const std::string> args) {
    const std::vector<OptionSpec> spec{{"--out"}, {"--lod"}, {"--method"}, {"--feature-angle"}, {"--curvature-weight"}, {"--samples"}, {"--range"}, {"--units"}};
    auto parsed = parseArgs(args, spec);
    auto fail = [](const std::string& m) {
        std::fprintf(stderr, "vitrine derive: %s\n", m.c_str());
        return kExitUsage;
    };
    if (!parsed) return fail(parsed.message());
    if (parsed->positional.size() != 1) return fail("expected exactly one MASTER mesh (see vitrine derive --help)");
    auto out = parsed->get("--out");
    if (!out) return fail("--out DIR is required");
    pipeline::derive::DeriveSettings s;
    if (auto m = parsed->get("--method")) {
        if (*m == "decimate") s.method = pipeline::derive::Method::Decimate;
        else if (*m == "quad") s.method = pipeline::derive::Method::Quad;
        else return fail("--method must be decimate or quad, not '" + *m + "'");
    }
    if (auto l = parsed->get("--lod")) {
        auto lods = parseLodList(*l);
        if (!lods) return fail(lods.message());
        s.lods = *lods;
    }
    if (auto a = parsed->get("--feature-angle")) {
        auto v = parseNumber(*a, "--feature-angle");
        if (!v) return fail(v.message());
        if (!(*v > 0 && *v < 180)) return fail("--feature-angle must be in (0, 180) degrees");
        s.decimate.featureAngleDeg = *v;
        s.quad.featureAngleDeg = *v;
    }
    if (auto a = parsed->get("--curvature-weight")) {
        auto v = parseNumber(*a, "--curvature-weight");
        if (!v) return fail(v.message());
        if (!(*v >= 0 && *v <= 2)) return fail("--curvature-weight must be in [0, 2]");
        const bool quadLevel = std::any_of(s.lods.begin(), s.lods.end(), [](const auto& l) { return l.name == pipeline::derive::kQuadLevel; });
        if (s.method != pipeline::derive::Method::Quad && !quadLevel)
            return fail("--curvature-weight applies to --method quad (or a level named quad) only");
        s.quad.curvatureWeight = *v;
    }
    if (auto n = parsed->get("--samples")) {
        auto v = parseInt(*n, "--samples");
        if (!v) return fail(v.message());
        if (*v < 0 || *v > 100000000) return fail("--samples must be in [0, 100000000]");
        s.deviation.samplesPerSurface = size_t(*v);
    }
    if (auto r = parsed->get("--range")) {
        auto v = parseNumber(*r, "--range");
        if (!v) return fail(v.message());
        if (!(*v > 0)) return fail("--range must be positive (mm)");
        s.colourRangeMm = *v;
    }
    if (auto u = parsed->get("--units")) {
        auto f = unitToMm(*u);
        if (!f) return fail(f.message());
        s.read.unitToMm = *f;
    }
    // Derived models are added to a package (or a new folder): never to a folder Vitrine did not make.
    const std::filesystem::path master = parsed->positional[0];
    if (std::error_code ec; !std::filesystem::is_regular_file(master, ec)) return fail(master.string() + ": no such file");
    const std::string owned[] = {"derived/", "report.json"};
    auto folder = pipeline::package::OutputFolder::open(*out, pipeline::package::OutputMode::Add, std::span(&master, 1), owned, "vitrine derive");
    if (!folder) return fail(folder.message());
    auto r = pipeline::derive::deriveModels(master, *out, s, pipeline::stderrProgress());
    if (!r) return fail(r.message());
    auto written = pipeline::derive::writeDerivedPackage(*out, *r, s);
    if (!written) return fail(written.message());
    if (auto p = folder->publish(); !p) return fail(p.message());
    bool reached = true;
    std::printf("master %s: %zu triangles\n", r->masterPath.c_str(), r->masterTriangles);
    for (const auto& l : r->lods) {
        const auto& d = l.deviation;
        std::printf("%-5s %8zu triangles (budget %zu, %s)  mean %+.5f  sigma %.5f  rms %.5f  hausdorff %.5f mm (%.4f %% of diagonal)  "
                    "within 1 sigma %.1f %%\n",
                    l.spec.name.c_str(), l.mesh.faces.size(), l.spec.triangles, l.budgetSource.c_str(), d.mean, d.stddev, d.rms,
                    d.hausdorff, d.percentOfDiagonal(d.hausdorff), d.withinOneSigmaPercent);
        reached &= l.decimate.reachedBudget;
    }
    std::printf("report %s\n", written->c_str());
    return reached ? kExitOk : kExitCheckFailed;
}

const Registrar kRegistrar{{"derive", "mid- and low-poly models from a master, with their measured deviation", kUsage, run}};

} // namespace
} // namespace vitrine::app
