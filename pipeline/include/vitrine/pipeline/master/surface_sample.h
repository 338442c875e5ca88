#pragma once
// Area-uniform random sampling of a surface, and the dense distance measurement built on it. Shared by
// the master's bound (remesh.h, master.h) and the derive stage's deviation (derive/deviation.h), so the
// master's distance figures and `vitrine compare`'s are sampled alike.
//
// Why dense: the remesher makes its vertices lie on the scan and checks its bound at a fixed stencil of
// points per face (remesh.h); a measurement at those same points would pass by construction. The dense
// figures come from random points drawn with their own fixed seed, independent of that stencil, so a face
// interior that bulges away between the stencil's points is seen (issue 16).
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/tri_mesh.h"

#include <cstdint>
#include <vector>

namespace vitrine::pipeline::master {

// `count` points uniform in area on `mesh` (Turk 1992, "Generating Textures on Arbitrary Surfaces Using
// Reaction-Diffusion", §4: pick a triangle with probability proportional to its area through the
// cumulative area table, then uniform barycentric coordinates by the square-root warp). The same mesh,
// count and seed always give the same points. Empty when the mesh has no area.
std::vector<glm::dvec3> areaUniformSamples(const TriMesh& mesh, size_t count, std::uint64_t seed);

struct DenseDistanceSettings {
    size_t samples = 200000;  // random area-uniform points on the `from` surface
    std::uint64_t seed = 0x5eed0b0dull; // fixed: the same meshes always give the same figures
};

// One-sided distance from the surface of `from` to the surface of `to`'s tree, in mm.
//   max: the largest distance over the random points AND every vertex and face centroid of `from`
//        (so it is never below distanceToSurface's max);
//   mean, rms: over the random points only, i.e. area-weighted;
//   fractionBeyond: the fraction of the random points farther than `bound` (mm): an estimate of the
//        fraction of `from`'s area beyond it (standard error sqrt(p(1-p)/samples)); 0 when bound <= 0;
//   samples: the random points (vertexSamples: the vertices and centroids added for the max).
struct DenseDistanceStats {
    double max = 0, mean = 0, rms = 0;
    double fractionBeyond = 0;
    size_t samples = 0, vertexSamples = 0;
};
DenseDistanceStats denseDistanceToSurface(const TriMesh& from, const AabbTree& to, double bound,
                                          const DenseDistanceSettings& settings = {});

} // namespace vitrine::pipeline::master
