// quad_bench [MESH] [--units U] [--faces N] [--samples N] [--subdivide L] [--threads T] [--curvature W]
// Input: as bench/decimate: the Stanford bunny from tests/node_modules (metres -> mm), subdivided 1-to-4
// at edge midpoints twice (69,451 -> 1,111,216 triangles; the same surface, denser). It runs
// pipeline/quad's quadRemesh() to N faces (default 21,000) and prints the wall and process CPU time,
// the stages' times, the faces reached, the quad fraction, the edge-length spread and the deviation
// from the input (pipeline/derive/deviation.h: RMS and symmetric Hausdorff, mm and % of diagonal).
// Peer: Instant Meshes (Jakob et al. 2015) is not packaged in Debian, so it cannot run in this process;
// its published figures for this kind of run (9.6 s on 2 threads, max deviation 0.48 % of the
// diagonal) are printed next to ours with the ratios. They come from a different machine and input.
#include "../common/bench_mesh.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/derive/deviation.h"
#include "vitrine/pipeline/quad/quad_remesh.h"

#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

using namespace vitrine;
using pipeline::master::TriMesh;

namespace {

constexpr double kImSeconds = 9.6;          // Instant Meshes, published: 1.1M -> 21k, 2 threads
constexpr double kImMaxDeviationPct = 0.48; // ... max deviation, % of the bounding-box diagonal

} // namespace

int main(int argc, char** argv) {
    bench::DenseInput in;
    size_t faces = 21000;
    int threads = 2;
    double curvature = pipeline::quad::QuadRemeshSettings{}.curvatureWeight;
    for (int i = 1; i < argc; ++i) {
        if (in.parse(argc, argv, i)) continue;
        const std::string a = argv[i];
        if (a == "--faces") {
            faces = std::stoul(bench::optionValue(argc, argv, i));
        } else if (a == "--curvature") {
            curvature = std::stod(bench::optionValue(argc, argv, i));
        } else if (a == "--threads") {
            threads = std::stoi(bench::optionValue(argc, argv, i));
        } else {
            return std::fprintf(stderr, "usage: quad_bench [MESH] [--units U] [--faces N] [--samples N] [--subdivide L] [--threads T] [--curvature W]\n"), 2;
        }
    }
    tbb::global_control threadLimit(tbb::global_control::max_allowed_parallelism, size_t(std::max(1, threads)));
    const std::string note = "; " + std::to_string(threads) + " threads";
    auto loaded = in.load(note.c_str());
    if (!loaded) return std::fprintf(stderr, "%s\n", loaded.message().c_str()), 2;
    const TriMesh& input = *loaded;
    const size_t samples = in.samples;

    pipeline::quad::QuadRemeshSettings s;
    s.targetFaces = faces;
    s.curvatureWeight = curvature;
    pipeline::quad::QuadRemeshReport rep;
    const double t0 = bench::wallSeconds(), c0 = bench::cpuSeconds();
    auto q = pipeline::quad::quadRemesh(input, s, &rep);
    const double wall = bench::wallSeconds() - t0, cpuS = bench::cpuSeconds() - c0;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage); // the peak so far: reading the input, subdividing it, the remesh
    const double peakMb = double(usage.ru_maxrss) / 1024.0;
    if (!q) return std::fprintf(stderr, "%s\n", q.message().c_str()), 1;
    const TriMesh tris = pipeline::quad::triangulate(*q);
    pipeline::derive::DeviationSettings ds;
    ds.samplesPerSurface = samples;
    auto dev = pipeline::derive::measureDeviation(input, tris, ds);
    if (!dev) return std::fprintf(stderr, "%s\n", dev.message().c_str()), 1;
    // Edge-length spread of the polygon edges.
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (const auto& f : q->faces) {
        const int n = f[3] == pipeline::quad::kNoVertex ? 3 : 4;
        for (int k = 0; k < n; ++k) edges.insert(std::minmax(f[k], f[(k + 1) % n]));
    }
    double sum = 0, sum2 = 0;
    for (auto [a, b] : edges) {
        const double l = glm::length(q->positions[a] - q->positions[b]);
        sum += l, sum2 += l * l;
    }
    const double mean = sum / double(edges.size()), cv = std::sqrt(std::max(0.0, sum2 / double(edges.size()) - mean * mean)) / mean;

    std::printf("\ntarget %zu faces: %zu faces (%zu quads, %zu triangles; quad fraction %.1f %%), %zu triangles in the glTF\n", faces,
                q->faces.size(), rep.quads, rep.triangles, 100.0 * q->quadFraction(), tris.faces.size());
    std::printf("  edge length h %.3f mm, polygon edges mean %.3f mm, CV %.3f; holes filled %zu, left open %zu, pinched vertices split %zu\n",
                rep.edgeLength, mean, cv, rep.polygonsSplit, rep.holesLeftOpen, rep.pinchedVertices);
    std::printf("  time: wall %.2f s, process CPU %.2f s (hierarchy %.2f, orientation %.2f, position %.2f, extraction %.2f s; %d pass(es), %zu levels)\n",
                wall, cpuS, rep.hierarchySeconds, rep.orientationSeconds, rep.positionSeconds, rep.extractionSeconds, rep.passes, rep.levels);
    std::printf("  memory: peak resident %.0f MB (the process up to the end of the remesh, input included)\n", peakMb);
    std::printf("  deviation: rms %.4f mm (%.4f %%), hausdorff %.4f mm (%.4f %% of diagonal; remesh -> input %.4f mm, input -> remesh %.4f mm)\n",
                dev->rms, dev->percentOfDiagonal(dev->rms), dev->hausdorff, dev->percentOfDiagonal(dev->hausdorff), dev->testToReference.maxAbs,
                dev->referenceToTest.maxAbs);
    std::printf("\nInstant Meshes (published, not run: no Debian package, so no peer in this process): %.1f s on 2 threads, max deviation %.2f %%\n",
                kImSeconds, kImMaxDeviationPct);
    std::printf("ratios vitrine / Instant Meshes: time %.2f (wall; this machine is shared, see the CPU time), "
                "CPU time %.2f (ours / 2 threads x %.1f s, an upper bound of theirs), max deviation %.2f\n",
                wall / kImSeconds, cpuS / (2 * kImSeconds), kImSeconds, dev->percentOfDiagonal(dev->hausdorff) / kImMaxDeviationPct);
    return 0;
}
