// `vitrine compare A B [--report FILE.json] [--colormap OUT.glb]`: deviation of B from A (pipeline/derive/deviation.h).
#include "args.h"
#include "command.h"

#include "vitrine/atomic_file.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/derive/derive.h"
#include "vitrine/pipeline/derive/deviation.h"

#include <cstdio>

namespace vitrine::app {
namespace {

constexpr std::string_view kUsage = R"(usage: vitrine compare REFERENCE TEST [options]

Measures how far the TEST surface deviates from the REFERENCE (a cloud-to-mesh distance like
CloudCompare's, measured in both directions; docs/derive.md): signed distances of every vertex and of
random area-uniform samples (fixed seed) on each surface to the other, the sign from the closest
triangle's normal (positive: TEST lies outside REFERENCE). Prints mean, standard deviation, RMS,
symmetric Hausdorff and the % of samples within mean +- 1 sigma, in mm and in % of the reference's
bounding-box diagonal. Meshes: .ply .obj .stl .gltf .glb (glTF in metres, others in --units).

  --report FILE.json   write every figure as JSON (atomically)
  --colormap OUT.glb   write TEST, subdivided to about REFERENCE's density, with its signed deviation
                       per vertex as COLOR_0 (blue - white - red)
  --range MM           colour map range (default: --sigma-clamp x sigma)
  --sigma-clamp K      colour map range in standard deviations (default 2)
  --samples N          random samples per surface (default 200000)
  --units mm|cm|m|in   unit of PLY/OBJ/STL files (default mm)

Exit codes: 0 measured, 2 bad arguments or input.
)";

int run(std::span<const std::string> args) {
    const std::vector<OptionSpec> spec{{"--report"}, {"--colormap"}, {"--range"}, {"--sigma-clamp"}, {"--samples"}, {"--units"}};
    auto parsed = parseArgs(args, spec);
    auto fail = [](const std::string& m) {
        std::fprintf(stderr, "vitrine compare: %s\n", m.c_str());
        return kExitUsage;
    };
    if (!parsed) return fail(parsed.message());
    if (parsed->positional.size() != 2) return fail("expected REFERENCE and TEST meshes (see vitrine compare --help)");
    MeshReadOptions read;
    if (auto u = parsed->get("--units")) {
        auto f = unitToMm(*u);
        if (!f) return fail(f.message());
        read.unitToMm = *f;
    }
    pipeline::derive::DeviationSettings ds;
    if (auto n = parsed->get("--samples")) {
        auto v = parseInt(*n, "--samples");
        if (!v) return fail(v.message());
        if (*v < 0 || *v > 100000000) return fail("--samples must be in [0, 100000000]");
        ds.samplesPerSurface = size_t(*v);
    }
    double range = 0, sigmaClamp = 2.0;
    if (auto r = parsed->get("--range")) {
        auto v = parseNumber(*r, "--range");
        if (!v) return fail(v.message());
        if (!(*v > 0)) return fail("--range must be positive (mm)");
        range = *v;
    }
    if (auto k = parsed->get("--sigma-clamp")) {
        auto v = parseNumber(*k, "--sigma-clamp");
        if (!v) return fail(v.message());
        if (!(*v > 0)) return fail("--sigma-clamp must be positive");
        sigmaClamp = *v;
    }
    pipeline::master::TriMesh meshes[2];
    for (int i = 0; i < 2; ++i) {
        const std::string& path = parsed->positional[size_t(i)];
        auto scene = readScene(path, read);
        if (!scene) return fail(scene.message());
        auto m = pipeline::master::meshFromScene(*scene);
        if (!m) return fail(path + ": " + m.message());
        meshes[i] = std::move(*m);
    }
    auto r = pipeline::derive::measureDeviation(meshes[0], meshes[1], ds);
    if (!r) return fail(r.message());
    auto row = [&](const char* name, double mm) { std::printf("%-22s %12.6f mm  %9.5f %% of diagonal\n", name, mm, r->percentOfDiagonal(mm)); };
    std::printf("reference %s (%zu triangles), test %s (%zu triangles), %zu samples\n", parsed->positional[0].c_str(),
                meshes[0].faces.size(), parsed->positional[1].c_str(), meshes[1].faces.size(), r->samples);
    row("mean", r->mean);
    row("standard deviation", r->stddev);
    row("rms", r->rms);
    row("hausdorff (symmetric)", r->hausdorff);
    row("max test->reference", r->testToReference.maxAbs);
    row("max reference->test", r->referenceToTest.maxAbs);
    std::printf("%-22s %12.2f %%\n", "within +-1 sigma", r->withinOneSigmaPercent);
    std::printf("%-22s %12.6f mm\n", "diagonal", r->diagonal);
    if (auto path = parsed->get("--report"))
        if (auto w = writeFileAtomically(std::filesystem::path(*path), std::string_view(pipeline::derive::deviationJson(*r) + "\n")); !w)
            return fail(w.message());
    if (auto path = parsed->get("--colormap")) {
        const double scale = pipeline::derive::deviationColourRange(*r, range, sigmaClamp);
        const auto coloured = pipeline::derive::deviationColourMap(meshes[0], meshes[1], scale);
        if (!coloured) return fail(coloured.message());
        if (auto w = pipeline::derive::writeModelGlb(*path, *coloured, "deviation", parsed->positional[1], 0.0, scale); !w) return fail(w.message());
        std::printf("colour map %s: COLOR_0, blue -%g mm .. white 0 .. red +%g mm\n", path->c_str(), scale, scale);
    }
    return kExitOk;
}

const Registrar kRegistrar{{"compare", "deviation of one mesh from another (mean, sigma, RMS, Hausdorff; colour map)", kUsage, run}};

} // namespace
} // namespace vitrine::app
