#pragma once
// The photogrammetry front end (docs/reconstruct.md): photographs -> COLMAP structure from motion ->
// a dense workspace (undistorted images, sparse model in COLMAP's text format, stereo/ for depth and
// normal maps) -> after the MVS stage has written its maps, COLMAP's fusion and Poisson meshing.
//
// Workspace layout written by reconstructSparse into `workdir`:
//   workdir/images/            undistorted photos (PINHOLE), at most Settings::maxImageSize px per side
//   workdir/sparse/            the largest model, text format (cameras.txt, images.txt, points3D.txt)
//   workdir/stereo/            depth_maps/, normal_maps/, consistency_graphs/, fusion.cfg, patch-match.cfg
//   workdir/colmap/            COLMAP's working files: database.db, the photos' links, the mapper's
//                              models, and colmap.log (every run's output)
#include "vitrine/pipeline/progress.h"
#include "vitrine/pipeline/reconstruct/colmap_driver.h"
#include "vitrine/pipeline/reconstruct/workspace.h"
#include "vitrine/result.h"

#include <filesystem>
#include <string>
#include <vector>

namespace vitrine::pipeline::reconstruct {

enum class Matcher { Exhaustive, Sequential };

struct ReconstructSettings {
    ColmapSettings colmap;           // binary and threads (every *.num_threads option gets colmap.threads)
    // Feature extraction (SIFT on the CPU): at most this many features per photo. Matching time grows
    // with its square (docs/reconstruct.md has the figures); 4000 is ample for photos of one object.
    int maxFeatures = 4000;
    int maxExtractionImageSize = 2000; // photos are downscaled to this side for SIFT (COLMAP's default is 3200)
    // "SIMPLE_RADIAL" (one focal length, one radial term) suits a phone; "PINHOLE" or "OPENCV" also work.
    std::string cameraModel = "SIMPLE_RADIAL";
    Matcher matcher = Matcher::Exhaustive;
    int sequentialOverlap = 10;      // sequential matcher: each photo is matched with the next N
    // The reconstruction fails when fewer than this fraction of the photos register in the largest model.
    double minRegisteredFraction = 0.75;
    int maxImageSize = 2000;         // image_undistorter: the dense workspace's images, px per side (-1: as taken)
    // Time limits per stage, seconds.
    double extractTimeout = 900, matchTimeout = 1800, mapperTimeout = 1800, undistortTimeout = 600, convertTimeout = 120;
};

struct StageTime {
    std::string stage;  // "feature_extractor", "exhaustive_matcher", "mapper", "image_undistorter", ...
    double seconds = 0;
};

struct ReconstructResult {
    size_t photosGiven = 0;
    size_t photosRegistered = 0;          // in the largest model
    size_t models = 0;                    // models the mapper made (1 when every photo connected)
    std::vector<std::string> unregistered; // the photos' file names missing from the largest model
    SparseModel model;                    // workdir/sparse, as read back
    std::filesystem::path workspace;      // = workdir
    std::vector<StageTime> stages;
    int photoWidth = 0, photoHeight = 0;
};

// Photographs -> sparse model -> dense workspace. Errors, each one message and nothing half-done left
// under workdir/sparse: fewer than 3 photos; a photo missing or unreadable (named); photos of different
// sizes or from different cameras (named, with both sizes or models); colmap missing or failing or timing
// out; fewer than minRegisteredFraction of the photos registered ("12 of 40 photos registered: too little
// overlap or texture"). `workdir` must be empty or absent.
Result<ReconstructResult> reconstructSparse(const std::vector<std::filesystem::path>& photos, const std::filesystem::path& workdir,
                                            const ReconstructSettings& settings, const ProgressFn& progress = {});

// report.json's text for a sparse reconstruction (docs/reconstruct.md lists the fields): photos given and
// registered (and which did not), mean reprojection error (px), sparse points, mean track length, the
// camera, seconds per stage. `note` (may be empty) says what was not done.
// With `dense` and `fuse` (either may be null) it also holds the dense stage: per photo its source views and
// depth-map coverage, the fused points, the mesh's faces and their seconds. With `markers`, the marker
// scale and frame (markers.h, markerReportJson), and `scaled` says whether the files are in mm.
struct DenseResult;
struct FuseResult;
struct MarkerResult;
std::string reconstructReportJson(const ReconstructResult& result, const ReconstructSettings& settings, const std::string& note,
                                  const DenseResult* dense = nullptr, const FuseResult* fuse = nullptr, size_t meshFaces = 0,
                                  const MarkerResult* markers = nullptr);

struct FuseSettings {
    ColmapSettings colmap;
    std::string inputType = "geometric"; // which maps: stereo/*/NAME.geometric.bin or .photometric.bin
    // stereo_fusion: a fused point needs this many consistent pixels, within these reprojection (px),
    // relative depth and normal (degrees) errors of the first one. COLMAP's defaults except the
    // reprojection error, 1 px instead of 2: each fused point takes every pixel within that radius of
    // its reprojection in every view, so 2 px left one point per about 4x4 pixels of each view, a cloud
    // too sparse for the Poisson trim, which then removed most of the scan (docs/reconstruct.md, "Coverage").
    int minNumPixels = 5;
    double maxReprojError = 1.0, maxDepthError = 0.01, maxNormalError = 10.0;
    // poisson_mesher (Kazhdan & Hoppe 2013, screened Poisson): octree depth and the trim value, which
    // removes the surface where the sample density is low (COLMAP's default trim is 10; 0 keeps all).
    int poissonDepth = 11;
    double poissonTrim = 7.0;
    bool mesh = true;
    // The maps' pixel (col, row) holds the surface seen through the pixel's centre, (col + 0.5, row + 0.5)
    // in COLMAP's image coordinates, as our MVS computes them. COLMAP's fusion back-projects pixel
    // (col, row) through the integer coordinate (its fusion.cc), so it is run on a copy of the workspace
    // whose cameras' principal points are moved by half a pixel (colmap/fusion/): the same rays, exactly.
    // False for maps sampled at the integer coordinates, as COLMAP's own patch_match_stereo writes them.
    bool mapsAtPixelCentres = true;
    double fusionTimeout = 1800, meshTimeout = 1800;
};

struct FuseResult {
    std::filesystem::path fusedPly;  // workspace/fused.ply
    std::filesystem::path meshPly;   // workspace/meshed-poisson.ply (empty when not meshed)
    size_t fusedPoints = 0;
    std::vector<StageTime> stages;
};

// stereo_fusion then poisson_mesher on the maps someone (the MVS stage) wrote into workspace/stereo/.
// Errors: a workspace that is not one (no sparse/ or images/), an image of stereo/fusion.cfg without its
// depth or normal map (named), colmap failures, fusion that produced no points.
Result<FuseResult> fuseAndMesh(const std::filesystem::path& workspace, const FuseSettings& settings, const ProgressFn& progress = {});

} // namespace vitrine::pipeline::reconstruct
