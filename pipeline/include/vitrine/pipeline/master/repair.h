#pragma once
// Mesh repair for scans (the first step of the master stage). Every step is counted in RepairReport.
// Order: weld coincident vertices -> drop degenerate and duplicate faces -> split non-manifold edges
// and vertices -> orient faces consistently (and outward, for closed components) -> remove small
// floating components -> fill small holes. The result is an oriented 2-manifold (with boundary).
#include "vitrine/pipeline/master/tri_mesh.h"

namespace vitrine::pipeline::master {

struct RepairSettings {
    double weldTolerance = 0.0;          // mm; 0 welds exactly coincident positions only
    double degenerateArea = 1e-12;       // mm^2: faces with less area are dropped
    double floaterFraction = 0.05;       // components whose bbox diagonal < this x the model's are removed
    size_t maxHoleEdges = 200;           // holes with more boundary edges stay open
    double maxHoleFraction = 0.1;        // ... or with a perimeter above this x the model's bbox diagonal
};

struct RepairReport {
    size_t inputVertices = 0, inputFaces = 0;
    size_t weldedVertices = 0;           // vertices merged into another
    size_t degenerateFaces = 0;          // repeated index or zero area
    size_t duplicateFaces = 0;           // same three vertices as an earlier face
    size_t nonManifoldEdges = 0;         // edges with more than two faces (their extra faces detached)
    size_t nonManifoldVertexSplits = 0;  // vertex copies made so that every vertex has one fan
    size_t flippedFaces = 0;             // faces reversed to agree with their neighbours (or face outward)
    size_t componentsFound = 0;
    size_t floatingComponentsRemoved = 0, floatingFacesRemoved = 0;
    size_t holesFound = 0, holesFilled = 0, holeFacesAdded = 0;
    size_t holesLeftOpen = 0;
    size_t outputVertices = 0, outputFaces = 0;
};

// Repairs `mesh` in place. Error when nothing is left (e.g. every face degenerate).
Result<RepairReport> repairMesh(TriMesh& mesh, const RepairSettings& settings = {});

// Boundary loops of an oriented manifold mesh, as vertex sequences (helper shared with classify).
std::vector<std::vector<std::uint32_t>> boundaryLoops(const TriMesh& mesh);

} // namespace vitrine::pipeline::master
