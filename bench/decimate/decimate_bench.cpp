// decimate_bench [MESH] [--units U] [--targets N,N,...] [--samples N]
// Input: the Stanford bunny from tests/node_modules (metres -> mm), subdivided 1-to-4 at edge
// midpoints twice (69,451 -> 1,111,216 triangles; the surface is unchanged, only denser). For each
// target count it runs vitrine's decimate() and meshopt_simplify (no error limit, default options) in
// this process and prints the time of each, the triangles each reached, and each result's deviation
// from the input (pipeline/derive/deviation.h: RMS and symmetric Hausdorff, mm and % of diagonal),
// and the ratios vitrine / meshoptimizer.
#include "../common/bench_mesh.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/derive/decimate.h"
#include "vitrine/pipeline/derive/deviation.h"

#include <meshoptimizer.h>

#include <cstdio>
#include <cstdlib>
#include <string>

using namespace vitrine;
using pipeline::master::TriMesh;

int main(int argc, char** argv) {
    bench::DenseInput in;
    std::vector<size_t> targets{111121, 21000};
    for (int i = 1; i < argc; ++i) {
        if (in.parse(argc, argv, i)) continue;
        const std::string a = argv[i];
        if (a == "--targets") {
            targets.clear();
            const std::string t = bench::optionValue(argc, argv, i);
            for (size_t p = 0; p < t.size();) {
                const size_t q = t.find(',', p);
                targets.push_back(std::stoul(t.substr(p, q - p)));
                p = q == std::string::npos ? t.size() : q + 1;
            }
        } else {
            return std::fprintf(stderr, "usage: decimate_bench [MESH] [--units U] [--targets N,..] [--samples N] [--subdivide L]\n"), 2;
        }
    }
    auto loaded = in.load();
    if (!loaded) return std::fprintf(stderr, "%s\n", loaded.message().c_str()), 2;
    const TriMesh& input = *loaded;
    const double diag = pipeline::master::bounds(input).diagonal();
    const size_t samples = in.samples;

    std::vector<float> fpos(input.positions.size() * 3);
    for (size_t i = 0; i < input.positions.size(); ++i)
        for (int k = 0; k < 3; ++k) fpos[3 * i + size_t(k)] = float(input.positions[i][k]);
    std::vector<unsigned> indices;
    indices.reserve(input.faces.size() * 3);
    for (const auto& f : input.faces) indices.insert(indices.end(), f.begin(), f.end());

    pipeline::derive::DeviationSettings ds;
    ds.samplesPerSurface = samples;
    for (size_t target : targets) {
        pipeline::derive::DecimateSettings s;
        s.targetTriangles = target;
        pipeline::derive::DecimateReport rep;
        double t0 = bench::wallSeconds(), c0 = bench::cpuSeconds();
        auto ours = pipeline::derive::decimate(input, s, &rep);
        const double tOurs = bench::wallSeconds() - t0, cOurs = bench::cpuSeconds() - c0;
        if (!ours) return std::fprintf(stderr, "%s\n", ours.message().c_str()), 1;

        std::vector<unsigned> dst(indices.size());
        float err = 0;
        t0 = bench::wallSeconds(), c0 = bench::cpuSeconds();
        const size_t n = meshopt_simplify(dst.data(), indices.data(), indices.size(), fpos.data(), fpos.size() / 3, sizeof(float) * 3,
                                          target * 3, 1.0f, 0, &err);
        const double tMo = bench::wallSeconds() - t0, cMo = bench::cpuSeconds() - c0;
        TriMesh theirs;
        theirs.positions = input.positions;
        for (size_t i = 0; i + 2 < n; i += 3) theirs.faces.push_back({dst[i], dst[i + 1], dst[i + 2]});
        pipeline::master::compactVertices(theirs);

        auto dOurs = pipeline::derive::measureDeviation(input, *ours, ds);
        auto dMo = pipeline::derive::measureDeviation(input, theirs, ds);
        if (!dOurs || !dMo) return std::fprintf(stderr, "deviation failed\n"), 1;
        std::printf("\ntarget %zu triangles\n", target);
        std::printf("%-14s %10s %9s %9s %12s %12s %10s %10s\n", "", "triangles", "wall s", "cpu s", "rms mm", "hausdorff mm", "rms %diag",
                    "haus %diag");
        std::printf("%-14s %10zu %9.3f %9.3f %12.5f %12.5f %10.5f %10.5f\n", "vitrine", ours->faces.size(), tOurs, cOurs, dOurs->rms,
                    dOurs->hausdorff, 100 * dOurs->rms / diag, 100 * dOurs->hausdorff / diag);
        std::printf("%-14s %10zu %9.3f %9.3f %12.5f %12.5f %10.5f %10.5f\n", "meshoptimizer", theirs.faces.size(), tMo, cMo, dMo->rms,
                    dMo->hausdorff, 100 * dMo->rms / diag, 100 * dMo->hausdorff / diag);
        std::printf("%-14s %10s %9.2f %9.2f %12.2f %12.2f\n", "ratio v/mo", "", tOurs / tMo, cOurs / cMo, dOurs->rms / dMo->rms,
                    dOurs->hausdorff / dMo->hausdorff);
        std::printf("vitrine refusals: link %zu, flip %zu; locked vertices %zu\n", rep.refusedLink, rep.refusedFlip, rep.lockedVertices);
    }
    return 0;
}
