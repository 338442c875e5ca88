#pragma once
// Multi-view PatchMatch stereo on the CPU (issue 14, the photogrammetry front end; docs/mvs.md).
// COLMAP's patch_match_stereo needs CUDA, so Vitrine estimates the dense depth maps itself. Ideas from:
//   [1] Galliani, Lasinger, Schindler 2015, "Massively Parallel Multiview Stereopsis by Surface Normal
//       Diffusion" (Gipuma), ICCV: red-black checkerboard propagation, slanted planes, top-k views.
//   [2] Xu, Tao 2019, "Multi-Scale Geometric Consistency Guided Multi-View Stereo" (ACMH/ACMM), CVPR:
//       adaptive checkerboard sampling (4 V-shaped near regions, 4 far strips), refinement combos.
//   [3] Schönberger, Zheng, Pollefeys, Frahm 2016, "Pixelwise View Selection for Unstructured
//       Multi-View Stereo", ECCV (COLMAP): bilateral NCC, geometric consistency term and filtering.
// The library has in-memory inputs and outputs only; reading a COLMAP workspace and writing its
// *.geometric.bin files is the COLMAP driver's job.
#include "vitrine/pipeline/progress.h"
#include "vitrine/result.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vitrine::pipeline::mvs {

// One undistorted pinhole view. Camera frame: x right, y down, z forward (COLMAP's convention);
// a world point X (mm) is at R X + t in the camera frame and at (fx x/z + cx, fy y/z + cy) in the
// image, pixel centres at integer coordinates.
struct View {
    std::string name;                           // for messages only (e.g. the image's file name)
    double fx = 0, fy = 0, cx = 0, cy = 0;      // pixels
    std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1}; // world-to-camera rotation, row-major
    std::array<double, 3> t{0, 0, 0};           // world-to-camera translation, mm
    int width = 0, height = 0;
    std::vector<float> image;                   // grey, linear, [0,1], row-major, width*height
    double depthMin = 0, depthMax = 0;          // camera-frame z range searched, mm (depthRangesFromSparse)
};

// A candidate source view of a reference view; higher score = better (selectSourceViews).
struct SourceView {
    int view = -1;
    double score = 0;
};

// A sparse (structure-from-motion) point and the views that observe it.
struct SparsePoint {
    std::array<double, 3> position{0, 0, 0}; // world, mm
    std::vector<int> views;                  // indices into the view list
};

struct MvsSettings {
    // Cost ([3] §4.2): bilateral-weighted NCC over a (2r+1)^2 window sampled every `windowStep` px,
    // through the homography of the pixel's plane. 5 and 2 give 6x6 = 36 samples over 11x11 px [1].
    int windowRadius = 5;
    int windowStep = 2;
    float sigmaColor = 0.2f;        // bilateral weight on grey-level difference ([3]: 0.2)
    float sigmaSpatial = 5.0f;      // bilateral weight on distance, px ([3]: the window radius)
    int maxSourceViews = 8;         // the best-scored sources used per reference view
    int topK = 3;                   // per pixel, the cost is the mean of the k best source views [1]
                                    // (k at most half the view's sources, rounded up)
    int perPixelSources = 4;        // from the 2nd sweep, a pixel scores candidates on the sources best for its
                                    // current plane, this many (>= topK; 0 = always all); docs/mvs.md
    // Search ([1], [2]).
    int iterations = 4;             // photometric red-black sweeps (each = red pass + black pass); [2]: 3, [3]: 5
    int geometricIterations = 2;    // extra sweeps whose cost adds the geometric term ([3] §4.3)
    float geometricWeight = 0.3f;   // weight of the forward-backward reprojection error ([3]: 0.3)
    float geometricMaxError = 3.0f; // px, truncation of that error ([3]: 3)
    // Filtering ([3] §4.4).
    float filterMaxCost = 0.8f;               // 1 - NCC (top-k mean) above this is removed
    int filterMinConsistentViews = 2;         // at most half the view's sources (at least 1) are asked
    float filterMaxReprojectionError = 1.0f;  // px, forward-backward, for a source to agree
    float filterMaxRelativeDepthDiff = 0.01f; // |z_src - z_projected| / z_projected, for a source to agree
    float filterMinTriangulationAngleDeg = 1.0f; // a source agreeing at a smaller angle does not count
    int filterMinRegionPixels = 0;            // speckles: smaller 4-connected regions removed; 0 = auto (max(16, 0.1% of pixels))
    float filterRegionRelativeDepthStep = 0.02f; // neighbours in one region differ in depth by less than this
    int maxImageSize = 2000;        // longest side; larger views are box-filtered down first (0 = never)
    int threads = 0;                // 0 = TBB's default. The output is byte-identical for any count.
    std::uint64_t seed = 1;         // the per-pixel random numbers are a hash of seed, view, pixel, sweep
    bool keepFilterStages = false;  // diagnostics: fill DepthMap::unfiltered and DepthMap::rejected
};

// Which filter removed a pixel (DepthMap::rejected; docs/mvs.md, "Filtering").
enum class Rejection : std::uint8_t { None = 0, Cost = 1, Consistency = 2, Speckle = 3 };

// One view's result, at the working resolution (the view's, or smaller when above maxImageSize).
// Exactly what COLMAP's depth_maps/*.geometric.bin and normal_maps/*.geometric.bin hold.
struct DepthMap {
    int width = 0, height = 0;
    double fx = 0, fy = 0, cx = 0, cy = 0; // the intrinsics at this resolution
    std::vector<float> depth;              // camera-frame z, mm; 0 = invalid; row-major
    std::vector<float> normal;             // unit, camera frame, facing the camera (n . ray < 0); xyz per pixel; 0 where invalid
                                           // (COLMAP's .bin holds the x plane, then y, then z: its writer reorders)
    std::vector<float> cost;               // photometric cost 1 - NCC (top-k mean) in [0,2]; 2 where invalid
    // Only with MvsSettings::keepFilterStages (empty otherwise): the depth of the final hypothesis before
    // any filter, and per pixel the first filter that removed it (Rejection).
    std::vector<float> unfiltered;
    std::vector<std::uint8_t> rejected;
};
struct DepthMaps {
    std::vector<DepthMap> maps; // one per input view, same order
};

// Dense depth and normal maps of every view. sources[i] lists view i's source views (any order; the
// best `maxSourceViews` by score are used). Errors (message "mvs: ..." naming the view): view count
// and source list count differ, an empty or non-finite image or a size mismatch, a non-finite or
// non-positive focal length, a non-finite or non-orthonormal rotation, a bad depth range, a view
// without source views, a source index out of range or equal to the view, bad settings.
Result<DepthMaps> estimateDepthMaps(const std::vector<View>& views, const std::vector<std::vector<SourceView>>& sources,
                                    const MvsSettings& settings = {}, const ProgressFn& progress = {});

// Source views of every view from the sparse points they share (in the manner of COLMAP's and
// Goesele et al. 2007's view selection): each shared point scores min(1, (angle / 5 deg)^2), where
// angle is its triangulation angle; a pair whose median angle is under minTriangulationAngleDeg is
// not a candidate. The lists are sorted by score, best first, and hold at most settings.maxSourceViews.
struct ViewSelectionSettings {
    int maxSourceViews = 8;
    double minSharedPoints = 8;
    double minTriangulationAngleDeg = 1.0;
    double goodTriangulationAngleDeg = 5.0;
};
Result<std::vector<std::vector<SourceView>>> selectSourceViews(const std::vector<View>& views,
                                                               const std::vector<SparsePoint>& points,
                                                               const ViewSelectionSettings& settings = {});

// Each view's depth range from the sparse points it observes: the 1st and 99th percentile of their
// camera-frame z, widened by `margin` (0.25: [0.75 z1, 1.25 z99], as COLMAP's undistorter does).
// Writes View::depthMin/depthMax. Error: a view observing no point in front of it.
Result<void> depthRangesFromSparse(std::vector<View>& views, const std::vector<SparsePoint>& points, double margin = 0.25);

} // namespace vitrine::pipeline::mvs
