// bench_remesh [SCAN [UNIT_TO_MM [TARGET_MM [SUBDIVISIONS]]]]
// Default: the Stanford bunny (stl-models, metres -> mm) subdivided twice (1-to-4 midpoint split):
// 1.1 M triangles, target edge 1.0 mm, 3 iterations. Runs, on the same input and target:
//   A. CGAL 5.5 PMP::isotropic_remeshing (uniform, no distance bound);
//   B. Vitrine remesh(), uniform, no bound (the like-for-like timing);
//   C. Vitrine remesh(), curvature-adaptive with the 0.05 mm bound (what `vitrine master` runs).
// For each: seconds, faces, edge-length mean / stddev / relative stddev / fraction within
// [4/5, 4/3] of the target, and the distance input -> output (input vertices and face centroids to
// the output surface) max / mean / RMS in mm, measured with the same AABB tree for all three.
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/remesh.h"
#include "vitrine/pipeline/master/repair.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <cstdio>
#include <map>

using namespace vitrine;
using namespace vitrine::pipeline::master;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<K::Point_3>;

static TriMesh subdivide(const TriMesh& m) {
    TriMesh out;
    out.positions = m.positions;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
        auto key = std::minmax(a, b);
        auto it = mid.find(key);
        if (it != mid.end()) return it->second;
        out.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
        return mid[key] = std::uint32_t(out.positions.size() - 1);
    };
    for (const auto& f : m.faces) {
        const auto ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
        out.faces.push_back({f[0], ab, ca});
        out.faces.push_back({f[1], bc, ab});
        out.faces.push_back({f[2], ca, bc});
        out.faces.push_back({ab, bc, ca});
    }
    return out;
}

static void print(const char* name, double seconds, const TriMesh& out, const TriMesh& input, double target) {
    const EdgeStats e = edgeStats(out, target);
    const AabbTree tree(out);
    const DistanceStats d = distanceToSurface(input, tree);
    std::printf("%-34s %8.2f s %9zu faces  edge mean %.3f sd %.3f rel %.3f within %.1f%%  in->out max %.4f mean %.4f rms %.4f mm\n", name, seconds,
                out.faces.size(), e.mean, e.stddev, e.relStddev, 100 * e.withinTarget, d.max, d.mean, d.rms);
}

int main(int argc, char** argv) {
    const std::string path = argc > 1 ? argv[1] : std::string(VITRINE_NODE_MODULES) + "/stl-models/objects/bunny.bin.stl";
    MeshReadOptions ro;
    ro.unitToMm = argc > 2 ? std::atof(argv[2]) : 1000.0;
    const double target = argc > 3 ? std::atof(argv[3]) : 1.0;
    const int subdivisions = argc > 4 ? std::atoi(argv[4]) : 2;
    const int iterations = 3;
    auto scene = readScene(path, ro);
    if (!scene) { std::fprintf(stderr, "%s\n", scene.message().c_str()); return 2; }
    auto mesh = meshFromScene(*scene);
    if (!mesh) { std::fprintf(stderr, "%s\n", mesh.message().c_str()); return 2; }
    TriMesh input = *mesh;
    if (auto r = repairMesh(input); !r) { std::fprintf(stderr, "%s\n", r.message().c_str()); return 2; }
    for (int i = 0; i < subdivisions; ++i) input = subdivide(input);
    std::printf("input: %s, %zu faces, mean edge %.3f mm; target %.3f mm, %d iterations\n", path.c_str(), input.faces.size(), meanEdgeLength(input), target,
                iterations);

    // A. CGAL.
    CgalMesh cm;
    std::vector<CgalMesh::Vertex_index> vi;
    for (const auto& p : input.positions) vi.push_back(cm.add_vertex(K::Point_3(p.x, p.y, p.z)));
    for (const auto& f : input.faces) cm.add_face(vi[f[0]], vi[f[1]], vi[f[2]]);
    auto t0 = std::chrono::steady_clock::now();
    CGAL::Polygon_mesh_processing::isotropic_remeshing(faces(cm), target, cm, CGAL::parameters::number_of_iterations(iterations));
    const double cgalSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cm.collect_garbage();
    TriMesh cgalOut;
    for (auto v : cm.vertices()) { const auto& p = cm.point(v); cgalOut.positions.push_back({p.x(), p.y(), p.z()}); }
    for (auto f : cm.faces()) {
        std::array<std::uint32_t, 3> t{};
        int k = 0;
        for (auto v : vertices_around_face(cm.halfedge(f), cm)) if (k < 3) t[k++] = std::uint32_t(v.idx());
        cgalOut.faces.push_back(t);
    }
    print("A CGAL 5.5 isotropic_remeshing", cgalSeconds, cgalOut, input, target);

    // B. Vitrine, like for like.
    RemeshSettings s;
    s.targetEdge = target;
    s.iterations = iterations;
    s.adaptive = false;
    s.maxDistance = 0;
    RemeshReport rb;
    auto b = remesh(input, s, &rb);
    if (!b) { std::fprintf(stderr, "%s\n", b.message().c_str()); return 2; }
    print("B vitrine uniform, unbounded", rb.seconds, *b, input, target);

    // C. Vitrine, adaptive and bounded.
    s.adaptive = true;
    s.maxDistance = 0.05;
    RemeshReport rc;
    auto c = remesh(input, s, &rc);
    if (!c) { std::fprintf(stderr, "%s\n", c.message().c_str()); return 2; }
    print("C vitrine adaptive, 0.05 mm bound", rc.seconds, *c, input, target);
    std::printf("bound met (C): %s (measured in->out %.4f, out->in %.4f mm)\n", rc.boundMet ? "yes" : "NO", rc.inputToOutputMax, rc.outputToInputMax);
    std::printf("time ratio CGAL / vitrine (B): %.2f\n", cgalSeconds / std::max(rb.seconds, 1e-9));
    return 0;
}
