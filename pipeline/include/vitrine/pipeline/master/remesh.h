#pragma once
// Isotropic remeshing with a verified bound on the distance to the input (Botsch & Kobbelt 2004,
// "A Remeshing Approach to Multiresolution Modeling", §3: split edges longer than 4/3 L, collapse
// edges shorter than 4/5 L, flip edges toward valence 6 (4 on the boundary), tangential relaxation,
// projection back onto the input surface).
//
// Extensions over CGAL 5.5's isotropic_remeshing (uniform, unbounded; see bench/remesh):
//   - curvature-adaptive target: L(x) = clamp(2 sqrt(2 r e - e^2), minEdge, maxEdge) with r = 1/kappa
//     the local radius of curvature of the input and e = maxDistance / 2: the chord length whose
//     sagitta is e, so that the faces' deviation stays inside the bound;
//   - a bound on the distance to the input (mm): collapses and flips whose new faces or edges move
//     away from the input by more than maxDistance are refused; after the iterations it is ENFORCED
//     both ways at every input vertex and at a barycentric stencil of every face of the input and of
//     the result (a grid of about targetEdge/3, and a grid of 2 maxDistance around the points that
//     come within half the bound) and at 100k fresh random points per surface and round, held to 90 %
//     of maxDistance: result faces that leave it are split, and input points beyond it become vertices
//     of the result, until nothing fails or refineRounds is spent (docs/report.md, "How the bound is
//     enforced and measured");
//   - the bound is then VERIFIED independently: verifySamples random area-uniform points on each
//     surface (surface_sample.h, a seed of their own) measured to the other surface. boundMet follows
//     that dense measurement, never the stencil's own (issue 16: on a range scan the vertex/centroid
//     check passed while 0.13 % of the area lay beyond the bound, up to 0.84 mm).
//   - sharp features (dihedral angle above featureAngleDeg) and boundaries are kept: such edges are
//     never flipped, their vertices are not relaxed and only collapse along them; corners stay.
//   - vertex colours are carried: every vertex takes the input's colour at its projection.
#include "vitrine/pipeline/master/surface_sample.h"
#include "vitrine/pipeline/master/tri_mesh.h"

namespace vitrine::pipeline::master {

// remesh() refuses settings whose edge length would give more faces than this for the input's area
// (about 200 bytes a face in the half-edge mesh: 10 GB); the message states the estimated count.
inline constexpr size_t kMaxRemeshFaces = 50'000'000;

struct RemeshSettings {
    double targetEdge = 0;       // mm; required (> 0). The uniform target and the default maxEdge.
    double minEdge = 0;          // mm; 0: targetEdge / 4
    double maxEdge = 0;          // mm; 0: targetEdge
    bool adaptive = true;        // false: uniform targetEdge everywhere (as CGAL)
    double maxDistance = 0.05;   // mm; <= 0 disables the bound (and its refinement)
    double featureAngleDeg = 45; // dihedral angle above which an edge is a sharp feature
    int iterations = 5;
    int refineRounds = 20;      // enforcement rounds; after the first, only where the last one changed something
    size_t verifySamples = 200000; // random area-uniform points per surface for the dense verification
};

struct EdgeStats {
    double mean = 0, stddev = 0, min = 0, max = 0; // mm
    double relStddev = 0;      // stddev / mean
    double withinTarget = 0;   // fraction of edges within [4/5, 4/3] of their local target
};

struct RemeshReport {
    size_t inputFaces = 0, outputFaces = 0, outputVertices = 0;
    size_t splits = 0, collapses = 0, flips = 0;
    size_t collapsesRefused = 0, flipsRefused = 0; // refused because of the distance bound
    size_t refinementSplits = 0, refinementRounds = 0;
    size_t featureEdges = 0, boundaryEdges = 0;
    EdgeStats edges;
    double inputToOutputMax = 0, inputToOutputMean = 0, inputToOutputRms = 0; // mm
    double outputToInputMax = 0, outputToInputMean = 0, outputToInputRms = 0; // mm
    // The stencil-free dense verification (surface_sample.h): input -> output and output -> input.
    DenseDistanceStats inputToOutputDense, outputToInputDense;
    double maxDistance = 0;    // the bound used, mm
    bool stencilBoundMet = true; // the vertex/centroid maxima above <= maxDistance (self-checking: informative only)
    bool boundMet = true;      // both DENSE maxima <= maxDistance (maxDistance <= 0: true)
    double seconds = 0;
};

// Edge-length statistics of a mesh; `target` (mm, > 0) for withinTarget, else the mean.
EdgeStats edgeStats(const TriMesh& mesh, double target = 0);

// Remeshes `input` (an oriented manifold: repairMesh's output). Error on invalid settings or a
// non-manifold input.
Result<TriMesh> remesh(const TriMesh& input, const RemeshSettings& settings, RemeshReport* report = nullptr);

} // namespace vitrine::pipeline::master
