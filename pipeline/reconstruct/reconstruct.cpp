// Structure from motion with COLMAP (Schönberger & Frahm 2016, "Structure-from-Motion Revisited"), driven
// as subprocesses (colmap_driver.h). docs/reconstruct.md explains each option and gives the timings.
#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/pipeline/reconstruct/reconstruct.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace vitrine::pipeline::reconstruct {
namespace {

namespace fs = std::filesystem;

std::string num(int v) { return std::to_string(v); }

// The options every COLMAP run gets: glog to stderr only (COLMAP otherwise leaves log files in /tmp),
// the random seed fixed so that two runs on the same photos give the same model.
std::vector<std::string> common(std::vector<std::string> args) {
    args.insert(args.end(), {"--log_to_stderr", "1", "--random_seed", "1"});
    return args;
}

struct PhotoInfo {
    fs::path path;
    std::string name; // in the workspace (no white space)
    int width = 0, height = 0;
    std::string make, model;
};

Result<PhotoInfo> probePhoto(const fs::path& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) return makeError(path.string() + ": is a folder; give the photos themselves (e.g. " + (path / "*.jpg").string() + ")");
    if (!fs::is_regular_file(path, ec)) return makeError(path.string() + ": no such photo");
    auto in = OIIO::ImageInput::open(path.string());
    if (!in) return makeError(path.string() + ": cannot read it as an image (" + OIIO::geterror() + ")");
    const OIIO::ImageSpec& spec = in->spec();
    PhotoInfo p;
    p.path = path;
    p.width = spec.width, p.height = spec.height;
    p.make = spec.get_string_attribute("Make");
    p.model = spec.get_string_attribute("Model");
    in->close();
    if (p.width < 64 || p.height < 64) return makeError(path.string() + ": " + num(p.width) + "x" + num(p.height) + " px is too small for feature matching");
    // FreeImage (which COLMAP reads photos with) knows these; other formats OpenImageIO reads would fail later.
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    static const std::set<std::string> known{".jpg", ".jpeg", ".png", ".tif", ".tiff", ".bmp", ".ppm", ".pgm"};
    if (!known.count(ext)) return makeError(path.string() + ": photos must be JPEG, PNG, TIFF, BMP or PPM (what COLMAP reads)");
    return p;
}

// The photos' names in COLMAP's workspace: the file name with white space replaced (COLMAP's text model
// cannot hold a name with spaces), unique.
Result<void> assignNames(std::vector<PhotoInfo>& photos) {
    std::map<std::string, const PhotoInfo*> seen;
    for (auto& p : photos) {
        std::string n = p.path.filename().string();
        for (char& c : n)
            if (c == ' ' || c == '\t' || static_cast<unsigned char>(c) < 0x20) c = '_';
        auto [it, fresh] = seen.emplace(n, &p);
        if (!fresh) return makeError(p.path.string() + " and " + it->second->path.string() + " have the same file name; rename one");
        p.name = n;
    }
    return {};
}

// One camera for the whole set (COLMAP's --ImageReader.single_camera): one phone, one zoom. Photos of
// different sizes or from different camera models cannot share intrinsics; say which.
Result<void> checkOneCamera(const std::vector<PhotoInfo>& photos) {
    const PhotoInfo& a = photos.front();
    for (const auto& b : photos) {
        if (b.width != a.width || b.height != a.height)
            return makeError("photos of different sizes: " + a.path.string() + " is " + num(a.width) + "x" + num(a.height) + " px, " + b.path.string() +
                             " is " + num(b.width) + "x" + num(b.height) +
                             " px; one reconstruction takes photos of one camera at one size (reconstruct each size separately)");
        if (b.make + b.model != a.make + a.model)
            return makeError("photos from different cameras: " + a.path.string() + " (" + a.make + " " + a.model + ") and " + b.path.string() + " (" +
                             b.make + " " + b.model + "); one reconstruction takes photos of one camera");
    }
    return {};
}

int registeredIn(const SparseModel& m) { return int(m.images.size()); }

} // namespace

Result<ReconstructResult> reconstructSparse(const std::vector<fs::path>& photoPaths, const fs::path& workdir, const ReconstructSettings& s,
                                            const ProgressFn& progress) {
    auto report = [&](std::string_view stage, double f) {
        if (progress) progress(stage, f);
    };
    if (photoPaths.size() < 3)
        return makeError("reconstruct: " + std::to_string(photoPaths.size()) +
                         " photo(s) given; structure from motion needs at least 3 (in practice 20 or more, all around the object)");
    if (!(s.maxFeatures >= 100 && s.maxFeatures <= 100000)) return makeError("reconstruct: the feature limit must be in [100, 100000]");
    if (!(s.minRegisteredFraction >= 0 && s.minRegisteredFraction <= 1)) return makeError("reconstruct: minRegisteredFraction must be in [0, 1]");
    std::vector<PhotoInfo> photos;
    for (const auto& p : photoPaths) {
        auto info = probePhoto(p);
        if (!info) return info.error();
        photos.push_back(*info);
    }
    if (auto r = assignNames(photos); !r) return r.error();
    if (auto r = checkOneCamera(photos); !r) return r.error();

    std::error_code ec;
    // Empty, or holding only the manifest of the output folder it is being built in (output_folder.h).
    if (fs::exists(workdir, ec))
        for (const auto& e : fs::directory_iterator(workdir, ec))
            if (e.path().filename() != package::kManifestName) return makeError(workdir.string() + ": the workspace folder must be empty");
    const fs::path work = workdir / "colmap", links = work / "photos", db = work / "database.db", models = work / "models", log = work / "colmap.log";
    fs::create_directories(links, ec);
    fs::create_directories(models, ec);
    if (ec) return makeError(workdir.string() + ": cannot create the workspace: " + ec.message());
    // A photo under the workspace's parent folder (vitrine process's corrected photos/ beside
    // reconstruction/ in its staging package; a sibling of `vitrine reconstruct`'s output) is linked
    // relatively, so that the link still holds once the staging folder is renamed into place; any other
    // photo absolutely.
    const fs::path home = fs::absolute(workdir).lexically_normal().parent_path();
    for (const auto& p : photos) {
        const fs::path target = fs::absolute(p.path).lexically_normal(), inside = target.lexically_relative(home);
        const bool relative = !inside.empty() && *inside.begin() != "..";
        fs::create_symlink(relative ? target.lexically_relative(fs::absolute(links).lexically_normal()) : target, links / p.name, ec);
        if (ec) return makeError((links / p.name).string() + ": cannot link the photo: " + ec.message());
    }

    ReconstructResult out;
    out.photosGiven = photos.size();
    out.workspace = workdir;
    out.photoWidth = photos[0].width, out.photoHeight = photos[0].height;
    const std::string threads = num(s.colmap.threads);
    auto stage = [&](const std::string& name, const std::vector<std::string>& args, double timeout) -> Result<void> {
        report(name, 0.0);
        auto r = runColmap(s.colmap, name, common(args), log, timeout);
        if (!r) return r.error();
        out.stages.push_back({name, r->seconds});
        report(name, 1.0);
        return {};
    };

    // 1. SIFT features on the CPU, capped: matching time grows with the square of the count.
    if (auto r = stage("feature_extractor",
                       {"--database_path", db.string(), "--image_path", links.string(), "--ImageReader.single_camera", "1", "--ImageReader.camera_model",
                        s.cameraModel, "--SiftExtraction.use_gpu", "0", "--SiftExtraction.num_threads", threads, "--SiftExtraction.max_num_features",
                        num(s.maxFeatures), "--SiftExtraction.max_image_size", num(s.maxExtractionImageSize)},
                       s.extractTimeout);
        !r)
        return r.error();
    // 2. Matching: every pair (exhaustive), or each photo with the next ones in name order (sequential,
    // for photos taken in order around a turntable; loop detection would need a vocabulary tree file).
    if (s.matcher == Matcher::Exhaustive) {
        if (auto r = stage("exhaustive_matcher", {"--database_path", db.string(), "--SiftMatching.use_gpu", "0", "--SiftMatching.num_threads", threads},
                           s.matchTimeout);
            !r)
            return r.error();
    } else {
        if (auto r = stage("sequential_matcher",
                           {"--database_path", db.string(), "--SiftMatching.use_gpu", "0", "--SiftMatching.num_threads", threads,
                            "--SequentialMatching.overlap", num(s.sequentialOverlap), "--SequentialMatching.loop_detection", "0"},
                           s.matchTimeout);
            !r)
            return r.error();
    }
    // 3. Incremental mapping. It may make several models when the photos fall into unconnected groups.
    auto mapped = stage("mapper",
                        {"--database_path", db.string(), "--image_path", links.string(), "--output_path", models.string(), "--Mapper.num_threads", threads},
                        s.mapperTimeout);
    std::vector<fs::path> modelDirs;
    for (const auto& e : fs::directory_iterator(models, ec))
        if (e.is_directory() && fs::exists(e.path() / "cameras.bin")) modelDirs.push_back(e.path());
    std::sort(modelDirs.begin(), modelDirs.end());
    // The mapper exits with 1 ("failed to create sparse model") when no two photos could start a model:
    // that is the photos' fault, not COLMAP's. A crash or a time-out stays what it is.
    if (!mapped && (!modelDirs.empty() || mapped.message().find("failed (exit") == std::string::npos)) return mapped.error();
    if (modelDirs.empty())
        return makeError("0 of " + std::to_string(photos.size()) + " photos registered: too little overlap or texture (COLMAP found no two photos to start a model from; log: " +
                         log.string() + ")");
    out.models = modelDirs.size();
    // The largest model (most registered photos) is the reconstruction; the others are fragments.
    fs::path best;
    SparseModel bestModel;
    double convertSeconds = 0;
    for (const auto& dir : modelDirs) {
        const fs::path txt = work / "models_txt" / dir.filename();
        fs::create_directories(txt, ec);
        auto r = runColmap(s.colmap, "model_converter", common({"--input_path", dir.string(), "--output_path", txt.string(), "--output_type", "TXT"}), log,
                           s.convertTimeout);
        if (!r) return r.error();
        convertSeconds += r->seconds;
        auto m = readTextModel(txt);
        if (!m) return makeError("reconstruct: COLMAP's model is unreadable: " + m.message());
        if (best.empty() || registeredIn(*m) > registeredIn(bestModel)) best = dir, bestModel = std::move(*m);
    }
    out.stages.push_back({"model_converter", convertSeconds});
    out.photosRegistered = size_t(registeredIn(bestModel));
    std::set<std::string> registered;
    for (const auto& im : bestModel.images) registered.insert(im.name);
    for (const auto& p : photos)
        if (!registered.count(p.name)) out.unregistered.push_back(p.name);
    if (double(out.photosRegistered) < s.minRegisteredFraction * double(photos.size()) || out.photosRegistered < 3) {
        std::string names;
        for (size_t i = 0; i < out.unregistered.size() && i < 8; ++i) names += (i ? ", " : "") + out.unregistered[i];
        if (out.unregistered.size() > 8) names += ", ... (" + std::to_string(out.unregistered.size() - 8) + " more)";
        char need[64];
        std::snprintf(need, sizeof need, "%.0f %%", 100.0 * s.minRegisteredFraction);
        return makeError(std::to_string(out.photosRegistered) + " of " + std::to_string(photos.size()) +
                         " photos registered: too little overlap or texture (at least " + need + " must register" +
                         (out.models > 1 ? "; the photos fell into " + std::to_string(out.models) + " unconnected groups" : std::string()) +
                         "); not registered: " + names);
    }

    // 4. Undistortion into the dense workspace (PINHOLE cameras, as the MVS stage and stereo_fusion need).
    if (auto r = stage("image_undistorter",
                       {"--image_path", links.string(), "--input_path", best.string(), "--output_path", workdir.string(), "--output_type", "COLMAP",
                        "--max_image_size", num(s.maxImageSize)},
                       s.undistortTimeout);
        !r)
        return r.error();
    // The workspace's model in the text format (COLMAP reads either; text is what our reader and a person
    // can read).
    const fs::path sparse = workdir / "sparse";
    auto conv = runColmap(s.colmap, "model_converter", common({"--input_path", sparse.string(), "--output_path", sparse.string(), "--output_type", "TXT"}), log,
                          s.convertTimeout);
    if (!conv) return conv.error();
    out.stages.push_back({"model_converter", conv->seconds});
    for (const char* f : {"cameras.bin", "images.bin", "points3D.bin"}) fs::remove(sparse / f, ec);
    // COLMAP's helper scripts for its own (CUDA) patch-match; this workspace is meant for ours.
    for (const char* f : {"run-colmap-geometric.sh", "run-colmap-photometric.sh"}) fs::remove(workdir / f, ec);
    auto m = readTextModel(sparse);
    if (!m) return makeError("reconstruct: the dense workspace's model is unreadable: " + m.message());
    out.model = std::move(*m);
    if (out.model.images.size() != out.photosRegistered)
        return makeError("reconstruct: image_undistorter kept " + std::to_string(out.model.images.size()) + " of the " +
                         std::to_string(out.photosRegistered) + " registered photos (log: " + log.string() + ")");
    // Merge the two model_converter entries into one.
    double convert = 0;
    std::vector<StageTime> merged;
    for (const auto& st : out.stages)
        if (st.stage == "model_converter") convert += st.seconds;
        else merged.push_back(st);
    merged.push_back({"model_converter", convert});
    out.stages = std::move(merged);
    return out;
}

} // namespace vitrine::pipeline::reconstruct
