#pragma once
// Deviation of a test surface from a reference surface: the seed's Table 12, measured like
// CloudCompare's cloud-to-mesh (C2M) distance but in both directions.
//   Samples: every vertex plus `samplesPerSurface` area-uniform random points (fixed seed, so a run
//   is reproducible; the sampler of pipeline/master/surface_sample.h, which the master's bound uses
//   too) on EACH surface. A sample on the test surface is measured to the closest point
//   of the reference (AABB tree, pipeline/master/aabb_tree.h); a sample on the reference to the
//   closest point of the test surface.
//   Sign: from the closest triangle's face normal (outward for consistently oriented meshes).
//   Signs are oriented so that positive always means "the test surface lies outside the reference"
//   (reference samples are negated), so both sample sets pool into one signed distribution.
//   Figures (mm, and % of the reference's bounding-box diagonal): mean, standard deviation, RMS of
//   the pooled signed distances; symmetric Hausdorff = the largest |distance| in either direction;
//   the percentage of pooled samples within mean ± 1 sigma.
// Bad input: an empty mesh or non-finite coordinates give an error naming `what`.
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/result.h"

#include <cstdint>
#include <string>
#include <vector>

namespace vitrine::pipeline::derive {

struct DeviationSettings {
    size_t samplesPerSurface = 200000; // random area-uniform samples on each surface (plus every vertex)
    std::uint64_t seed = 12345;        // fixed: the same meshes always give the same figures
};

struct OneSidedDeviation {
    double mean = 0, stddev = 0, rms = 0, maxAbs = 0; // mm, signed as described above
    size_t samples = 0;
};

struct DeviationReport {
    double mean = 0, stddev = 0, rms = 0;   // pooled signed distances, mm
    double hausdorff = 0;                   // symmetric Hausdorff, mm
    double withinOneSigmaPercent = 0;       // % of pooled samples in [mean - sigma, mean + sigma]
    double diagonal = 0;                    // reference bounding-box diagonal, mm
    OneSidedDeviation testToReference, referenceToTest;
    size_t samples = 0;
    std::vector<float> vertexDeviation;     // per test vertex: signed distance to the reference, mm
    double seconds = 0;
    double percentOfDiagonal(double mm) const { return diagonal > 0 ? 100.0 * mm / diagonal : 0.0; }
};

Result<DeviationReport> measureDeviation(const master::TriMesh& reference, const master::TriMesh& test,
                                         const DeviationSettings& settings = {});
// The same against a reference whose search tree the caller built once (vitrine derive measures and
// maps every level against one master).
Result<DeviationReport> measureDeviation(const master::AabbTree& reference, const master::TriMesh& test,
                                         const DeviationSettings& settings = {});

// Diverging blue-white-red colour map (linear RGBA, for COLOR_0): -range -> blue, 0 -> white,
// +range -> red, clamped beyond. range <= 0 is treated as 1 mm.
glm::vec4 deviationColour(double distanceMm, double rangeMm);

// The colour range (mm) for a map: rangeMm when > 0, else k * sigma of the report (k = sigmaClamp),
// the usual CloudCompare choice.
double deviationColourRange(const DeviationReport& report, double rangeMm = 0, double sigmaClamp = 2.0);

// The deviation colour map of `test`, as a mesh for the viewer and the report's pictures: `test`
// subdivided 1-to-4 at edge midpoints (flat: the same surface) once, and again while that keeps it
// under the reference's triangle count (at most 4M triangles), each vertex coloured by its own
// signed distance to `reference` (deviationColour with rangeMm). Colours at the test's own vertices
// alone would miss what lies between them: a remesher projects its vertices onto the reference, so
// its map would be all white, and a decimator's vertices sit outside a convex part whose face
// interiors lie inside. Errors as measureDeviation.
Result<master::TriMesh> deviationColourMap(const master::TriMesh& reference, const master::TriMesh& test, double rangeMm);
Result<master::TriMesh> deviationColourMap(const master::AabbTree& reference, const master::TriMesh& test, double rangeMm);

// The same scale shown on the reference itself: a copy of `reference` whose vertices are coloured by
// the test's signed deviation there (minus the reference vertex's signed distance to the test, so
// positive still means the test lies outside). For the master against its scan: the master's vertices
// lie on the scan by construction (the remesh projects them), while the scan's own vertices show
// where the master departs from it.
Result<master::TriMesh> deviationColourMapOnReference(const master::TriMesh& reference, const master::TriMesh& test, double rangeMm);

// JSON object with every figure above (no per-vertex arrays), for report.json and `vitrine compare`.
std::string deviationJson(const DeviationReport& report, int indent = 2);

} // namespace vitrine::pipeline::derive
