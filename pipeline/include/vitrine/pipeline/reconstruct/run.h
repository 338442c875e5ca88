#pragma once
// The whole photogrammetry front end as one call (docs/reconstruct.md, "Flow"), shared by `vitrine
// reconstruct` and `vitrine process PHOTOS...`: structure from motion (reconstructSparse) -> the markers'
// scale and frame applied to the sparse model (scaleFromMarkers, transformModel) -> our PatchMatch depth maps
// (estimateDense) -> COLMAP's fusion and Poisson meshing (fuseAndMesh) -> workdir/scan.ply, and
// workdir/report.json. The caller owns the folder rules (package/output_folder.h): `workdir` is a folder
// inside a staging folder, empty or absent.
#include "vitrine/pipeline/progress.h"
#include "vitrine/pipeline/reconstruct/dense.h"
#include "vitrine/pipeline/reconstruct/markers.h"
#include "vitrine/pipeline/reconstruct/reconstruct.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vitrine::pipeline::reconstruct {

struct RunSettings {
    ReconstructSettings sparse;  // maxImageSize: the CLI's default is 1000 (the depth maps' cost, docs/mvs.md)
    DenseSettings dense;
    MarkerSettings markers;      // default: the sheet of assets/markers/ (aruco:4X4_50:40)
    FuseSettings fuse;
    bool sparseOnly = false;     // stop after the undistortion and the markers (no depth maps, no scan)
    RunSettings();               // the CLI's defaults: 1000 px images, 6 sources, Poisson depth 10
};

struct RunResult {
    ReconstructResult sparse;
    std::optional<MarkerResult> markers;  // when the markers gave a scale (the files are then in mm, marker frame)
    bool scaled = false;                  // markers found and --scale, when given, used: every file in mm
    std::string note;                     // what was not done or not used (empty when all is well)
    std::optional<DenseResult> dense;     // not with sparseOnly
    std::optional<FuseResult> fused;
    std::filesystem::path scanPly;        // workdir/scan.ply (empty with sparseOnly)
    size_t scanFaces = 0;
    std::string reportJson;               // what workdir/report.json holds: {"reconstruct": {...}}
    std::vector<std::string> lines;       // the figures of each stage, one line each, for the operator
};

// Errors (one line each, naming the photo or COLMAP's stage): those of reconstructSparse, estimateDense and
// fuseAndMesh, and a scan.ply that cannot be moved into place or read back. Markers that are missing are not
// an error: the result is then unscaled (scaled false, note says which markers were looked for).
Result<RunResult> runReconstruction(const std::vector<std::filesystem::path>& photos, const std::filesystem::path& workdir,
                                    const RunSettings& settings, const ProgressFn& progress = {});

} // namespace vitrine::pipeline::reconstruct
