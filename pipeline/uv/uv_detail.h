#pragma once
// Internal pieces of the UV atlas stage (atlas.h), shared by charts.cpp, lscm.cpp, pack.cpp,
// harden.cpp, metrics.cpp and atlas.cpp. Not a public interface.
#include "vitrine/pipeline/uv/atlas.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <cstdint>
#include <vector>

namespace vitrine::pipeline::uv::detail {

using master::TriMesh;

// Per-face geometry and edge adjacency of a validated mesh (mesh_info.cpp).
struct MeshInfo {
    const TriMesh* mesh = nullptr;
    std::vector<glm::dvec3> normal;          // unit face normal; (0,0,0) for a zero-area face
    std::vector<double> area;                // mm^2
    std::vector<glm::dvec3> centroid;        // mm
    // neighbour[f][k]: the face across edge (f[k], f[k+1]), -1 when the edge is a boundary, is shared
    // by more than two faces, or its two faces are oriented inconsistently (all of these are chart
    // borders). dihedral[f][k]: the angle between the two face normals, degrees (0 without neighbour).
    std::vector<std::array<int, 3>> neighbour;
    std::vector<std::array<float, 3>> dihedral;
    double totalArea = 0;
};
MeshInfo buildMeshInfo(const TriMesh& mesh);

// A chart: its faces (input face ids), its vertices (input vertex ids, local order), the faces in
// local vertex ids, and the local vertices' uv (mm after flattening; atlas uv in [0,1] after packing).
struct Chart {
    std::vector<std::uint32_t> faces;
    std::vector<std::uint32_t> vertices;
    std::vector<std::array<std::uint32_t, 3>> local;
    std::vector<glm::dvec2> uv;
    double area3d = 0; // mm^2
};
Chart makeChart(const MeshInfo& info, std::vector<std::uint32_t> faces);

// charts.cpp: the semantic partition (atlas.h, step 1). Returns one chart id per face, ids 0..n-1,
// every chart face-connected.
struct Partitioning {
    std::vector<int> chartOfFace;
    int charts = 0;
    Partition used = Partition::Organic;
    double sharpFraction = 0, flatFraction = 0;
};
Partitioning partitionCharts(const MeshInfo& info, const AtlasSettings& settings);
// Auto's statistics and verdict (atlas.h, choosePartition).
struct EdgeStatistics {
    double sharpFraction = 0, flatFraction = 0;
    Partition partition = Partition::Organic;
};
EdgeStatistics edgeStatistics(const MeshInfo& info, double featureAngleDeg);

// chart_topology.cpp. A chart is a disk when it is face-connected, its Euler characteristic
// V - E + F is 1 and its boundary edges form one loop.
bool isDisk(const MeshInfo& info, const std::vector<std::uint32_t>& faces);
// The face-connected pieces of a face set (adjacency of MeshInfo restricted to the set).
std::vector<std::vector<std::uint32_t>> connectedPieces(const MeshInfo& info, const std::vector<std::uint32_t>& faces);
// Cuts a chart of at least two faces in two at the median of its face centroids along their principal
// axis; returns the face-connected pieces (at least two).
std::vector<std::vector<std::uint32_t>> splitChart(const MeshInfo& info, const std::vector<std::uint32_t>& faces);

// lscm.cpp: flattens chart.uv by LSCM (Lévy et al. 2002 §4) and scales it so that its uv area equals
// its 3D area. Returns false when the sparse solve fails. Reports flipped triangles (uv signed area
// <= 0 where the 3D face has area) and the chart's normalised L2 stretch.
struct FlattenStats {
    size_t flipped = 0;
    double stretchL2 = 1;
};
bool flattenLscm(const MeshInfo& info, Chart& chart, FlattenStats& stats);
FlattenStats chartStats(const MeshInfo& info, const Chart& chart); // flips and normalised L2 of chart.uv
// arap.cpp: as-rigid-as-possible refinement (Liu et al. 2008) of a flattened chart, `iterations`
// local/global rounds, rescaled to the chart's 3D area. Keeps the previous uv (and returns false) when
// the result would have a flipped triangle or more L2 stretch.
bool refineArap(const MeshInfo& info, Chart& chart, int iterations, FlattenStats& stats);

// metrics.cpp: Sander et al. 2001 stretch of one triangle's uv -> surface map (uv in any unit).
struct TriangleStretch {
    double gammaMax = 0, gammaMin = 0, l2 = 0; // singular values and sqrt((G^2 + g^2) / 2)
    double uvArea = 0;                         // signed
};
TriangleStretch triangleStretch(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                                const glm::dvec2& q0, const glm::dvec2& q1, const glm::dvec2& q2);
// Fills the report's stretch, area and angle distortion fields from the final atlas.
void measureDistortion(const TriMesh& mesh, const std::vector<Chart>& charts, AtlasReport& report);

// pack.cpp: places the flattened charts (uv in mm, area = 3D area) into a size x size atlas with
// paddingPx empty texels between charts; on success rewrites every chart's uv to atlas uv in [0,1]
// (top-left origin) and returns the fill rate. packToSize finds the largest common scale (texels/mm)
// that fits: with the horizon packer, then (refine) with the bitmap packer.
struct Packed {
    double scale = 0;    // texels per mm
    double fillRate = 0; // analytic covered area / size^2
    std::vector<std::vector<glm::dvec2>> uv; // per chart, per local vertex, in [0,1]
};
void orientToMinimalBox(Chart& chart); // rotates uv to its minimal-area bounding box, min corner at 0
Packed packToSize(const std::vector<Chart>& charts, int size, int paddingPx, bool refine = true);

// The part of segment ab inside the vertical slab sa <= x <= sb, as the y values at its two ends (ya, yb).
// False when the segment misses the slab. Used by both packers' column profiles.
inline bool clipToSlab(const glm::dvec2& a, const glm::dvec2& b, double sa, double sb, double& ya, double& yb) {
    double t0 = 0, t1 = 1;
    const double dx = b.x - a.x;
    if (std::abs(dx) < 1e-300) {
        if (a.x < sa || a.x > sb) return false;
    } else {
        double ta = (sa - a.x) / dx, tb = (sb - a.x) / dx;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
        if (t0 > t1) return false;
    }
    ya = a.y + (b.y - a.y) * t0, yb = a.y + (b.y - a.y) * t1;
    return true;
}

inline glm::dvec2 rotate90(const glm::dvec2& p, int r) {
    switch (r & 3) {
    case 1: return {-p.y, p.x};
    case 2: return {-p.x, -p.y};
    case 3: return {p.y, -p.x};
    default: return p;
    }
}
// Where a chart went: atlas texel = rotate90(uv, rotation) * scale + offset.
struct ChartPlacement {
    int rotation = 0;
    glm::dvec2 offset{0};
};
// Cell grid of the packers: cells of ct texels, grid cells per side, d cells of dilation per chart.
struct PackGrid {
    int ct = 1, grid = 0, d = 0;
};
PackGrid packGrid(int size, int paddingPx);
// pack_bitmap.cpp: the bitmap packer; false when some chart does not fit.
bool packBitmap(const std::vector<Chart>& charts, const std::vector<size_t>& order, double scale, const PackGrid& g,
                std::vector<ChartPlacement>& out);

// harden.cpp: the output primitive (atlas.h, step 5).
void buildPrimitive(const TriMesh& mesh, const std::vector<Chart>& charts, double creaseAngleDeg, Atlas& atlas);

} // namespace vitrine::pipeline::uv::detail
