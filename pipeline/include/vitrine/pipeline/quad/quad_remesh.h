#pragma once
// Quad-dominant isotropic remeshing in the style of Instant Field-Aligned Meshes (Jakob, Tarini,
// Panozzo, Sorkine-Hornung 2015; "IM15" below). Written from the paper, no code taken from its
// implementation.
//   1. Multi-resolution hierarchy (IM15 §5): the vertex graph of the input is coarsened by pairing
//      neighbouring vertices (greedy matching, IM15's order: normal agreement times the larger / smaller
//      dual area, so vertices left unpaired on one level pair first on the next) until a few vertices
//      are left; each coarse vertex carries the area-weighted position and normal of its children.
//   2. Orientation field (IM15 §3.1, 4-RoSy, extrinsic compatibility "compat_orientation_extrinsic_4"):
//      Gauss-Seidel smoothing on every level, coarse to fine, on a greedy colouring of the graph so
//      that each colour is updated in parallel (TBB). Vertices on sharp edges (dihedral angle above
//      featureAngleDeg) and on the boundary are constrained to the feature's direction, so the field
//      follows creases and outlines. Elsewhere the extrinsic smoothness itself aligns the field with
//      the principal curvature directions (IM15 §3.1: a 4-RoSy frame along the principal directions
//      turns least between neighbours; measured: 92 % of the test torus's edges within 10 degrees).
//      Optionally (curvatureWeight > 0) each vertex's principal curvature direction joins the
//      smoothing as one more neighbour, weighted by the confidence in it: the shape operator (fitted to
//      the one-ring's normal differences, Rusinkiewicz 2004 §3) averaged over a radius ~h, its
//      anisotropy |k1 - k2| / (|k1| + |k2| + 0.1/h) (0 on umbilic and flat parts), 0 within 8 h of a
//      boundary or sharp feature and ramping to full at 12 h (so the two do not fight), times
//      curvatureWeight, capped at 2. On scans it costs quads (docs/quad.md), so it is off by default.
//      Levels finer than h / 3 (a dense scan's finest levels) get fineIterations sweeps only: the field
//      prolonged from the coarser level is already smooth at the scale of the lattice.
//   3. Position field (IM15 §3.2, 4-PoSy): the same smoothing of per-vertex lattice origins, each
//      rounded back to the lattice point nearest its vertex (IM15 eq. 8); vertices on features keep
//      their origin on the feature line (corners on the corner), so creases become lattice lines.
//   4. Extraction (IM15 §6): graph edges whose ends map to the same lattice point are collapsed
//      (union-find), edges one lattice step long become output edges; dangling and valence-2 vertices
//      are removed; faces are traced with the rotation system given by sorting each vertex's
//      neighbours by angle about its normal (so each output edge has exactly two sides, consistently
//      oriented with the input's normals). Faces of 3 and 4 vertices are kept; longer cycles are holes
//      and are triangulated by shortest diagonals when the input is closed there, else left open
//      (the input's boundary). A vertex where two fans touch (left by a cycle that visited it twice) is
//      duplicated, so every vertex is manifold. Output vertices are projected onto the input surface.
//   5. The target edge length h comes from the face budget (area ~ N * h^2); when the face count
//      misses the budget by more than budgetTolerance, h is rescaled once and steps 3-4 rerun.
// Units: millimetres in and out. Bad input (no faces, an index out of range, non-finite coordinates,
// a budget < 4) is an error naming the problem; nothing is modified.
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/pipeline/progress.h"
#include "vitrine/result.h"

#include <array>
#include <cstdint>
#include <vector>

namespace vitrine::pipeline::quad {

inline constexpr std::uint32_t kNoVertex = 0xffffffffu;

// A quad-dominant mesh: faces are quads, or triangles with [3] == kNoVertex. Counter-clockwise about
// the outward normal (the input's orientation).
struct QuadMesh {
    std::vector<glm::dvec3> positions; // mm
    std::vector<glm::vec4> colors;     // linear RGBA; empty or one per vertex (from the input's surface)
    std::vector<std::array<std::uint32_t, 4>> faces;

    size_t quadCount() const;
    size_t triangleCount() const { return faces.size() - quadCount(); }
    double quadFraction() const { return faces.empty() ? 0.0 : double(quadCount()) / double(faces.size()); }
};

struct QuadRemeshSettings {
    size_t targetFaces = 0;          // face budget (quads + triangles); sets the edge length h
    double targetEdgeLength = 0;     // mm; > 0 overrides targetFaces
    double featureAngleDeg = 60.0;   // dihedral angle above which an input edge is a sharp feature
    double minFeatureChain = 2.0;    // connected sharp edges shorter than this x h in all are ignored (noise); 0 keeps all
    double curvatureWeight = 0.0;    // extra pull towards principal curvature: weight = this x confidence x fade (cap 2); 0: off (docs/quad.md)
    int orientationIterations = 8;   // Gauss-Seidel sweeps per hierarchy level
    int positionIterations = 8;
    int fineIterations = 2;          // sweeps on levels finer than h / 3 (a dense scan's finest levels)
    double budgetTolerance = 0.1;    // rerun steps 3-4 once with a rescaled h beyond this relative miss
    size_t maxHoleEdges = 64;        // longer cycles of the extracted graph are left open
};

struct QuadRemeshReport {
    size_t inputVertices = 0, inputTriangles = 0;
    size_t featureVertices = 0, cornerVertices = 0, boundaryVertices = 0;
    size_t levels = 0;               // hierarchy levels
    double edgeLength = 0;           // the h finally used, mm
    int passes = 0;                  // position + extraction passes (1 or 2)
    size_t quads = 0, triangles = 0; // output faces
    size_t polygonsSplit = 0;        // faces of 5+ vertices triangulated (holes filled)
    size_t holesLeftOpen = 0;        // long cycles along the input's boundary, left open
    size_t removedVertices = 0;      // dangling / valence-2 vertices removed during extraction
    size_t pinchedVertices = 0;      // vertices where two fans touched, duplicated (one copy per extra fan)
    double seconds = 0, hierarchySeconds = 0, orientationSeconds = 0, positionSeconds = 0, extractionSeconds = 0;
};

Result<QuadMesh> quadRemesh(const master::TriMesh& input, const QuadRemeshSettings& settings, QuadRemeshReport* report = nullptr,
                            const ProgressFn& progress = {});

// Triangulates a quad-dominant mesh for glTF, adaptively: each quad is split along the diagonal whose
// two triangles both face the quad's normal (the cross product of its diagonals), the shorter one when
// both or neither do, but never along a diagonal that is already an edge of the mesh (which would make
// a non-manifold edge). Triangles are copied. Colours follow the vertices.
master::TriMesh triangulate(const QuadMesh& mesh);

} // namespace vitrine::pipeline::quad
