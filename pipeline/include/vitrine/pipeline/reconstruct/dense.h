#pragma once
// The dense stage of the photogrammetry front end (docs/reconstruct.md): our CPU PatchMatch stereo
// (pipeline/mvs, docs/mvs.md) on the dense workspace that reconstructSparse left, written back in
// COLMAP's own format so that `colmap stereo_fusion` fuses it (fuseAndMesh).
#include "vitrine/pipeline/mvs/patch_match.h"
#include "vitrine/pipeline/progress.h"
#include "vitrine/result.h"

#include <filesystem>
#include <string>
#include <vector>

namespace vitrine::pipeline::reconstruct {

struct DenseSettings {
    mvs::MvsSettings mvs;                 // its maxImageSize is ignored: the undistorter already sized the images
    mvs::ViewSelectionSettings selection;
    double depthMargin = 0.25;            // each view's depth range: its sparse points' 1st-99th percentile, widened by this
    bool keepMaps = false;                // diagnostics: return the maps in DenseResult::maps as well
};

struct DenseViewFigures {
    std::string image;
    int sources = 0;         // source views used
    double coverage = 0.0;   // fraction of the pixels with a depth after filtering
};

struct DenseResult {
    std::vector<DenseViewFigures> views;
    double seconds = 0.0;
    double cpuSecondsPerMegapixelPerSource = 0.0; // process CPU time / (megapixels x sources), the bench's figure
    std::vector<mvs::DepthMap> maps;              // with DenseSettings::keepMaps: one per view, in `views`' order
    std::vector<mvs::View> mvsViews;              // with keepMaps: the views as the MVS saw them (intrinsics, depth ranges; no images)
};

// Reads workspace/sparse (text model, PINHOLE cameras as image_undistorter leaves them) and the
// undistorted images, estimates a depth and normal map per registered image, and writes
// stereo/depth_maps/NAME.geometric.bin, stereo/normal_maps/NAME.geometric.bin (channel-planar float32,
// depth as camera-frame z, normals in the camera frame facing it) and stereo/fusion.cfg, which lists
// the images that got maps. Errors: a workspace without a model, a camera that is not a pinhole one, an
// unreadable image, a view without source views, no view with any depth.
Result<DenseResult> estimateDense(const std::filesystem::path& workspace, const DenseSettings& settings, const ProgressFn& progress = {});

} // namespace vitrine::pipeline::reconstruct
