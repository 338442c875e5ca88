#pragma once
// UV atlas and hardening for a derived model (the bake stage's first two steps: docs/architecture.md, docs/uv.md).
//   1. Charts (charts.cpp): a semantic partition. Organic surfaces: variational region growing with a
//      normal-cone bound (Cohen-Steiner et al. 2004 "Variational Shape Approximation" proxies, with
//      the cone / disk-likeness budget of D-Charts, Julius et al. 2005); geometric (man-made)
//      surfaces: split at sharp dihedral edges and by dominant normal direction (Lévy et al. 2002 §3
//      uses sharp features as chart borders). Auto decides from dihedral-angle statistics. Every chart
//      is made a topological disk (Euler characteristic 1, one boundary loop), cut otherwise.
//   2. Flattening (lscm.cpp): least squares conformal maps (Lévy et al. 2002 §4), two pinned vertices,
//      Eigen SimplicialLDLT on the normal equations, then ARAP refinement (arap.cpp, Liu et al. 2008),
//      kept only when it flips nothing and lowers the stretch. A chart whose map has a flipped triangle
//      or whose L2 stretch (Sander et al. 2001) exceeds maxChartStretch is split in two and redone.
//   3. Packing (pack.cpp): every chart scaled by its 3D area (even texel density), rotated to its
//      minimal-area bounding box, placed by the "Tetris" horizon packer of Lévy et al. 2002 §5
//      (sorted by height, four rotations tried), with paddingPx empty texels between charts at the
//      final size.
//   4. Texture size: the smallest 2^n, n in [8, 13], with A_n <= 2^(2n) / 100 * F_r (classify.h):
//      A_n = masterTriangles, F_r the fill rate in percent this packer achieved at that size.
//   5. Hardening (harden.cpp): vertices split along chart borders and, inside a chart, at creases sharper
//      than creaseAngleDeg; normals angle-weighted (Thürmer & Wüthrich 1998) over the vertex's faces in
//      its own chart and smoothing group only.
// Units: positions and lengths in mm; uv0 in the glTF convention ((0,0) = top-left, in [0,1]).
// Bad input (no faces, index out of range, a face repeating a vertex, NaN/inf positions, settings out
// of range) is an error naming the problem; nothing is returned half-built.
#include "vitrine/asset.h"
#include "vitrine/image.h"
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/pipeline/progress.h"
#include "vitrine/result.h"

#include <cstdint>
#include <vector>

namespace vitrine::pipeline::uv {

enum class Partition { Auto, Organic, Geometric };
const char* partitionName(Partition p);

struct AtlasSettings {
    Partition partition = Partition::Auto;
    size_t masterTriangles = 0;      // A_n; 0: the input mesh's own triangle count
    int size = 0;                    // > 0: texture side in texels (a power of two in [16, 16384]), overrides the rule
    int paddingPx = 4;               // empty texels between charts at the final size, in [0, 64]
    double featureAngleDeg = 40.0;   // dihedral angle above which an edge is sharp (a geometric chart border)
    double creaseAngleDeg = 60.0;    // hardened normals split where faces meet at more than this, inside a chart
                                     // too: the plain levels' shading (derive writes them split at the
                                     // decimator's feature angle, 60); 180: smooth within each chart
    double organicConeDeg = 65.0;    // organic: max angle between a face normal and its chart's mean normal
    int lloydIterations = 4;         // organic: variational (Lloyd) re-seeding rounds
    double minChartAreaFraction = 0.002; // charts smaller than this fraction of the area merge into a neighbour
    double maxChartStretch = 1.5;    // per-chart normalised L2 stretch above which a chart is split and redone
    int arapIterations = 5;          // ARAP refinement rounds after LSCM (Liu et al. 2008); 0: LSCM only
};

struct AtlasReport {
    Partition partition = Partition::Auto; // the partition used (Auto resolved)
    double sharpEdgeFraction = 0;  // Auto's statistics: share of edge length above featureAngleDeg
    double flatEdgeFraction = 0;   // share of edge length with a dihedral angle under 2 degrees
    size_t charts = 0;
    size_t splitsTopology = 0, splitsFlip = 0, splitsStretch = 0; // charts cut, by reason
    size_t arapCharts = 0;         // charts whose ARAP refinement was kept (no flip, less L2 stretch)
    int textureSize = 0;           // texels per side, power of two
    int paddingPx = 0;
    double fillRate = 0;           // 0..1: texels covered by triangles (analytic area) / textureSize^2
    double texelSizeMm = 0;        // mean (and, by construction, every chart's) texel edge on the surface, mm
    double stretchL2 = 0;          // Sander et al. 2001, normalised so that 1 is ideal
    double stretchLinf = 0;        // Sander et al. 2001 max singular value of the uv->surface map, normalised
    double areaDistortionMax = 0;  // max over triangles of max(r, 1/r), r = relative uv area / relative 3D area
    double areaDistortionMean = 0; // 3D-area-weighted mean of the same
    double angleDistortionMeanDeg = 0; // mean |uv angle - 3D angle| over triangle corners, degrees
    double angleDistortionMaxDeg = 0;
    size_t masterTriangles = 0;    // A_n used by the size rule
    bool sizeRuleMet = true;       // false when even 2^13 misses the inequality (or size was forced)
    double seconds = 0;
};

struct Atlas {
    asset::Primitive primitive;              // split vertices: positions (mm), hardened normals, uv0, colors (when the input had them), indices
    std::vector<std::uint32_t> sourceVertex; // per output vertex: its vertex in the input TriMesh
    std::vector<std::uint32_t> chartOfFace;  // per triangle (same order as the input faces)
    AtlasReport report;
};

Result<Atlas> buildAtlas(const master::TriMesh& mesh, const AtlasSettings& settings, const ProgressFn& progress = {});

// Auto's rule on a mesh's own edges: Geometric when at least 0.5 % of the interior edge length is sharper
// than featureAngleDeg and at least half lies flat (dihedral under 2 degrees), else Organic. The bake asks
// it of the master, not of each level: whether an artefact is machined is the object's property, while a
// level's tessellation moves its statistics (a 1,000-triangle gear wheel has 47 % flat edge length, its
// 8,000-triangle level 59 %) and would give one object charts of both kinds.
Partition choosePartition(const master::TriMesh& mesh, double featureAngleDeg = 40.0);

// A picture of the layout: size x size RGB8, each chart's triangles in its own colour, triangle edges
// darker, chart outlines black, empty texels dark grey. Image rows follow uv0's v (top row v = 0).
// size is clamped to [16, 8192].
ImageData renderAtlasLayout(const Atlas& atlas, int size);

} // namespace vitrine::pipeline::uv
