#pragma once
// Classification of a master model (the seed's Table 1) and the recommendations derived from it.
//   Measures: bounding box and its diagonal D (mm); resolution d = mean edge length (mm) and D/d;
//   spatial distribution from the box proportions (sorted extents e1 >= e2 >= e3: "1D" when
//   e2 < 0.2 e1, "2D" when e3 < 0.2 e1, else "3D"); topology: components, boundary loops, Euler
//   characteristic and genus g = (2c - chi - b) / 2; area, volume (closed meshes).
//   Cavity ratio: not estimated (it needs a convex hull or a visibility analysis); reported as null.
//   Score (0-8, higher = more complex): resolution log10(D/d) - 1 clamped to [0, 3]
//   + distribution (1D 0, 2D 1, 3D 2) + topology min(3, log2(1 + genus + boundary loops)).
//   Recommendations:
//     - master target edge = d (the remesher keeps the scan's resolution, made isotropic);
//     - distance bound = min(0.05 mm, D / 4000): the seed's 0.05 mm for sculptures, tighter for
//       small objects;
//     - triangle budgets: mid = clamp(50,000 * 2^(score/2), 20,000, 1,000,000), low = mid / 10,
//       never more than the master's own count;
//     - normal-map size 2^n: the smallest n in [8, 13] with A_n <= 2^(2n) / 100 * F_r, where A_n is
//       the master's triangle count (the detail the map must carry) and F_r the atlas fill rate in
//       percent (default 75): at least one texel of the used atlas area per master triangle.
#include "vitrine/pipeline/master/tri_mesh.h"

#include <optional>
#include <string>

namespace vitrine::pipeline::master {

struct ClassifySettings {
    double fillRatePercent = 75.0; // F_r
    double sculptureBound = 0.05;  // mm
};

struct Classification {
    Box box;
    double diagonal = 0;        // D, mm
    double meanEdge = 0;        // d, mm
    double resolutionRatio = 0; // D/d
    std::string distribution;   // "1D", "2D", "3D"
    double e2OverE1 = 0, e3OverE1 = 0;
    size_t vertices = 0, edges = 0, faces = 0, components = 0, boundaryLoops = 0;
    long long eulerCharacteristic = 0;
    long long genus = 0;
    bool closed = false;
    double area = 0, volume = 0; // mm^2, mm^3 (volume only meaningful when closed)
    std::optional<double> cavityRatio;
    double score = 0;
    // Recommendations.
    double targetEdge = 0;     // mm
    double maxDistance = 0;    // mm
    size_t midTriangles = 0, lowTriangles = 0;
    int normalMapExponent = 0; // n
    int normalMapSize = 0;     // 2^n texels per side
};

Classification classify(const TriMesh& mesh, const ClassifySettings& settings = {});

} // namespace vitrine::pipeline::master
