#pragma once
// Quadric-error decimation to a triangle budget (Garland & Heckbert 1997, "Surface Simplification
// Using Quadric Error Metrics"): greedy edge collapses ordered by the quadric error of the placed
// vertex.
//   Quadrics: area-weighted face planes (GH97 §5). Boundary edges, sharp edges (dihedral angle above
//   featureAngleDeg) and colour seams (CIEDE2000 between the edge's end colours above seamDeltaE) add
//   a plane through the edge perpendicular to its face, weighted by |e|^2 times the respective weight
//   (GH97 §4.3, "preserving boundaries"), so those curves survive.
//   Placement: the quadric's minimiser (3x3 solve) when well conditioned and near the edge, else the
//   better of the two ends and the midpoint (GH97 §4). A vertex on a boundary only moves along it.
//   Refused collapses (the counts are reported):
//     - the link condition fails (Dey et al. 1999: the common neighbours of u and v are exactly the
//       opposite vertices of the edge's faces), or an interior edge joins two boundary vertices, or a
//       neighbour would be left with fewer than 3 faces - so the result stays 2-manifold;
//     - a surrounding face's normal would rotate by more than maxNormalRotationDeg in this collapse,
//       or point away (> 90 deg) from its normal on the input, or a face would
//       become a sliver (quality 4*sqrt(3)*area / sum |e|^2 below minTriangleQuality) - no flips;
//     - a locked vertex (a spike tip: angle defect above tipAngleDefect radians on the input, e.g. the
//       porcupinefish's spines) or a boundary corner (the boundary turns by more than featureAngleDeg)
//       would be removed or moved: tips and outline corners stay where they are.
//   Colours (when present) are interpolated along the edge at the placed point's projection.
// The result is compacted (no unused vertices). Bad input (no faces, index out of range, NaN) is an
// error; a budget the refusals do not let it reach is reported (reachedBudget = false), not an error.
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/result.h"

namespace vitrine::pipeline::derive {

struct DecimateSettings {
    size_t targetTriangles = 0;          // the budget (faces); 0 or >= the input count: no change
    double boundaryWeight = 10.0;        // weight of boundary-edge constraint planes
    double featureWeight = 2.0;          // weight of sharp-edge constraint planes
    double featureAngleDeg = 60.0;       // dihedral angle above which an edge is a sharp feature
    double seamWeight = 2.0;             // weight of colour-seam constraint planes
    double seamDeltaE = 10.0;            // CIEDE2000 between edge ends above which an edge is a colour seam
    double maxNormalRotationDeg = 80.0;  // refuse collapses that rotate a face normal more than this
    double minTriangleQuality = 0.02;    // refuse collapses that create slivers below this quality (1 = equilateral)
    double tipAngleDefect = 2.5;         // radians; input vertices sharper than this are locked (0: none)
};

struct DecimateReport {
    size_t inputTriangles = 0, outputTriangles = 0, outputVertices = 0;
    size_t collapses = 0;
    size_t refusedLink = 0, refusedFlip = 0, refusedLocked = 0;
    size_t boundaryEdges = 0, featureEdges = 0, seamEdges = 0, lockedVertices = 0;
    bool reachedBudget = true;
    double seconds = 0;
};

Result<master::TriMesh> decimate(const master::TriMesh& input, const DecimateSettings& settings, DecimateReport* report = nullptr);

} // namespace vitrine::pipeline::derive
