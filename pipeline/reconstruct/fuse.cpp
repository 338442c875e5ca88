// Depth-map fusion and meshing with COLMAP: stereo_fusion (Schönberger et al. 2016, "Pixelwise View
// Selection for Unstructured Multi-View Stereo" §4.4: pixels of several views whose depths, normals and
// reprojections agree become one point) and poisson_mesher (Kazhdan & Hoppe 2013, "Screened Poisson
// Surface Reconstruction"), on the maps the MVS stage wrote into the workspace's stereo/ folder.
#include "vitrine/pipeline/reconstruct/reconstruct.h"

namespace vitrine::pipeline::reconstruct {
namespace {

namespace fs = std::filesystem;

std::string g(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

} // namespace

Result<FuseResult> fuseAndMesh(const fs::path& ws, const FuseSettings& s, const ProgressFn& progress) {
    std::error_code ec;
    if (!fs::is_directory(ws / "images", ec) || !(fs::exists(ws / "sparse" / "cameras.txt", ec) || fs::exists(ws / "sparse" / "cameras.bin", ec)))
        return makeError(ws.string() + ": not a dense workspace (expected images/ and a sparse/ model, as reconstructSparse writes)");
    if (s.inputType != "geometric" && s.inputType != "photometric") return makeError("fuse: the input type must be geometric or photometric");
    auto names = readFusionConfig(ws / "stereo" / "fusion.cfg");
    if (!names) return names.error();
    if (names->empty()) return makeError((ws / "stereo" / "fusion.cfg").string() + ": names no images");
    for (const auto& n : *names) {
        if (!fs::is_regular_file(ws / "images" / n, ec)) return makeError((ws / "images" / n).string() + ": missing (named in stereo/fusion.cfg)");
        if (!fs::is_regular_file(depthMapPath(ws, n, s.inputType), ec))
            return makeError(depthMapPath(ws, n, s.inputType).string() + ": missing: every image of stereo/fusion.cfg needs its depth map");
        if (!fs::is_regular_file(normalMapPath(ws, n, s.inputType), ec))
            return makeError(normalMapPath(ws, n, s.inputType).string() + ": missing: stereo_fusion reads a normal map for every depth map");
    }
    FuseResult out;
    out.fusedPly = ws / "fused.ply";
    fs::path fusionWs = ws;
    if (s.mapsAtPixelCentres) {
        auto model = readTextModel(ws / "sparse");
        if (!model) return model.error();
        for (CameraModel& c : model->cameras) {
            const size_t first = c.model == "SIMPLE_PINHOLE" ? 1 : c.model == "PINHOLE" ? 2 : 0;
            if (!first) return makeError((ws / "sparse").string() + ": camera " + std::to_string(c.id) + " is " + c.model + ", not a pinhole camera");
            c.params[first] -= 0.5, c.params[first + 1] -= 0.5;
        }
        fusionWs = ws / "colmap" / "fusion";
        fs::remove_all(fusionWs, ec);
        fs::create_directories(fusionWs, ec);
        if (auto w = writeTextModel(fusionWs / "sparse", *model); !w) return w.error();
        for (const char* d : {"images", "stereo"}) {
            fs::create_directory_symlink(fs::path("..") / ".." / d, fusionWs / d, ec);
            if (ec) return makeError((fusionWs / d).string() + ": cannot link the workspace's folder: " + ec.message());
        }
    }
    fs::remove(out.fusedPly, ec);
    const fs::path log = ws / "colmap" / "colmap.log";
    fs::create_directories(log.parent_path(), ec);
    const std::string threads = std::to_string(s.colmap.threads);
    if (progress) progress("stereo_fusion", 0.0);
    auto fused = runColmap(s.colmap, "stereo_fusion",
                           {"--workspace_path", fusionWs.string(), "--workspace_format", "COLMAP", "--input_type", s.inputType, "--output_type", "PLY",
                            "--output_path", out.fusedPly.string(), "--StereoFusion.num_threads", threads, "--StereoFusion.min_num_pixels",
                            std::to_string(s.minNumPixels), "--StereoFusion.max_reproj_error", g(s.maxReprojError), "--StereoFusion.max_depth_error",
                            g(s.maxDepthError), "--StereoFusion.max_normal_error", g(s.maxNormalError), "--log_to_stderr", "1"},
                           log, s.fusionTimeout);
    if (!fused) return fused.error();
    out.stages.push_back({"stereo_fusion", fused->seconds});
    if (progress) progress("stereo_fusion", 1.0);
    auto points = readFusedPly(out.fusedPly);
    if (!points) return makeError("fuse: " + points.message());
    out.fusedPoints = points->size();
    if (out.fusedPoints == 0)
        return makeError(out.fusedPly.string() + ": stereo_fusion fused no points: the depth maps do not agree with one another or with the cameras");
    if (!s.mesh) return out;
    out.meshPly = ws / "meshed-poisson.ply";
    if (progress) progress("poisson_mesher", 0.0);
    auto mesh = runColmap(s.colmap, "poisson_mesher",
                          {"--input_path", out.fusedPly.string(), "--output_path", out.meshPly.string(), "--PoissonMeshing.depth", std::to_string(s.poissonDepth),
                           "--PoissonMeshing.trim", g(s.poissonTrim), "--PoissonMeshing.num_threads", threads, "--log_to_stderr", "1"},
                          log, s.meshTimeout);
    if (!mesh) return mesh.error();
    out.stages.push_back({"poisson_mesher", mesh->seconds});
    if (progress) progress("poisson_mesher", 1.0);
    if (!fs::is_regular_file(out.meshPly, ec)) return makeError(out.meshPly.string() + ": poisson_mesher wrote no mesh (log: " + log.string() + ")");
    return out;
}

} // namespace vitrine::pipeline::reconstruct
