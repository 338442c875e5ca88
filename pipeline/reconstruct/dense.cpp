#include "vitrine/pipeline/reconstruct/dense.h"

#include "vitrine/colour.h"
#include "vitrine/image.h"
#include "vitrine/pipeline/reconstruct/workspace.h"

#include <chrono>
#include <ctime>
#include <map>

namespace vitrine::pipeline::reconstruct {
namespace {

namespace fs = std::filesystem;

double cpuSeconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

// The photo as linear grey in [0,1]: NCC is invariant to gain and offset but not to the sRGB curve, so
// 8- and 16-bit photos (sRGB-encoded JPEG, PNG, TIFF) are decoded first (IEC 61966-2-1); float images
// are taken as linear. Grey is Rec. 709 luminance.
Result<std::vector<float>> linearGrey(const fs::path& path, int width, int height) {
    auto img = readImage(path);
    if (!img) return img.error();
    if (img->width != width || img->height != height)
        return makeError(path.string() + ": " + std::to_string(img->width) + "x" + std::to_string(img->height) + " px, but its camera says " +
                         std::to_string(width) + "x" + std::to_string(height));
    std::vector<float> lut(65536);
    const bool encoded = img->type != PixelType::F32;
    const int levels = img->type == PixelType::U8 ? 256 : 65536;
    if (encoded)
        for (int i = 0; i < levels; ++i) lut[i] = float(colour::srgbDecode(double(i) / double(levels - 1)));
    auto lin = [&](float v) { return encoded ? lut[std::min(levels - 1, std::max(0, int(v * float(levels - 1) + 0.5f)))] : v; };
    std::vector<float> grey(size_t(width) * size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            float g;
            if (img->channels >= 3)
                g = 0.2126f * lin(img->get(x, y, 0)) + 0.7152f * lin(img->get(x, y, 1)) + 0.0722f * lin(img->get(x, y, 2));
            else
                g = lin(img->get(x, y, 0));
            grey[size_t(y) * size_t(width) + size_t(x)] = std::min(1.0f, std::max(0.0f, g));
        }
    return grey;
}

} // namespace

Result<DenseResult> estimateDense(const fs::path& ws, const DenseSettings& settings, const ProgressFn& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = cpuSeconds();
    auto model = readTextModel(ws / "sparse");
    if (!model) return model.error();
    if (model->images.empty()) return makeError((ws / "sparse").string() + ": the model has no registered images");

    // Views in the model's image order; sparse points refer to them by index.
    std::vector<mvs::View> views;
    std::map<std::uint32_t, int> viewOfImage;
    for (const ModelImage& im : model->images) {
        const CameraModel* cam = model->camera(im.cameraId);
        if (!cam) return makeError((ws / "sparse").string() + ": image " + im.name + " names a missing camera");
        if (cam->model != "PINHOLE" && cam->model != "SIMPLE_PINHOLE")
            return makeError((ws / "sparse").string() + ": camera " + std::to_string(cam->id) + " is " + cam->model +
                             ", not a pinhole camera: the dense stage needs the undistorted workspace (image_undistorter)");
        mvs::View v;
        v.name = im.name;
        // COLMAP puts pixel (0,0)'s corner at the origin, so its centre is at (0.5, 0.5); the MVS library
        // puts centres at integer coordinates.
        v.fx = cam->fx(), v.fy = cam->fy(), v.cx = cam->cx() - 0.5, v.cy = cam->cy() - 0.5; // (fuseAndMesh: mapsAtPixelCentres)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) v.R[size_t(r * 3 + c)] = im.R[c][r]; // glm is column-major
        v.t = {im.t.x, im.t.y, im.t.z};
        v.width = cam->width, v.height = cam->height;
        auto grey = linearGrey(ws / "images" / im.name, v.width, v.height);
        if (!grey) return grey.error();
        v.image = std::move(*grey);
        viewOfImage[im.id] = int(views.size());
        views.push_back(std::move(v));
        if (progress) progress("dense: reading photos", double(views.size()) / double(model->images.size()));
    }
    std::vector<mvs::SparsePoint> points;
    points.reserve(model->points.size());
    for (const ModelPoint& p : model->points) {
        mvs::SparsePoint s;
        s.position = {p.xyz.x, p.xyz.y, p.xyz.z};
        for (const TrackElement& t : p.track)
            if (auto it = viewOfImage.find(t.imageId); it != viewOfImage.end() && (s.views.empty() || s.views.back() != it->second))
                s.views.push_back(it->second);
        if (s.views.size() >= 2) points.push_back(std::move(s));
    }
    if (auto r = mvs::depthRangesFromSparse(views, points, settings.depthMargin); !r) return makeError("dense: " + r.message());
    auto sources = mvs::selectSourceViews(views, points, settings.selection);
    if (!sources) return makeError("dense: " + sources.message());
    mvs::MvsSettings ms = settings.mvs;
    ms.maxImageSize = 0;
    auto maps = mvs::estimateDepthMaps(views, *sources, ms, progress);
    if (!maps) return maps.error();

    DenseResult result;
    std::vector<std::string> fused;
    double megapixelSources = 0.0;
    for (size_t i = 0; i < views.size(); ++i) {
        const mvs::DepthMap& m = maps->maps[i];
        const size_t n = size_t(m.width) * size_t(m.height);
        DenseMap depth{m.width, m.height, 1, std::vector<float>(n)};
        DenseMap normal{m.width, m.height, 3, std::vector<float>(3 * n)};
        size_t valid = 0;
        for (size_t p = 0; p < n; ++p) {
            depth.data[p] = m.depth[p];
            valid += m.depth[p] > 0.0f;
            for (size_t c = 0; c < 3; ++c) normal.data[c * n + p] = m.normal[3 * p + c]; // interleaved -> planar
        }
        const int used = int(std::min<size_t>((*sources)[i].size(), size_t(ms.maxSourceViews)));
        result.views.push_back({views[i].name, used, double(valid) / double(n)});
        megapixelSources += double(n) * 1e-6 * double(used);
        if (valid == 0) continue;
        if (auto w = writeDenseMap(depthMapPath(ws, views[i].name), depth); !w) return w.error();
        if (auto w = writeDenseMap(normalMapPath(ws, views[i].name), normal); !w) return w.error();
        fused.push_back(views[i].name);
    }
    if (fused.empty()) return makeError(ws.string() + ": the dense stage found no depth in any photo (too little texture, or wrong cameras)");
    if (auto w = writeFusionConfig(ws / "stereo" / "fusion.cfg", fused); !w) return w.error();
    if (settings.keepMaps) {
        result.maps = std::move(maps->maps);
        for (mvs::View& v : views) v.image = {};
        result.mvsViews = std::move(views);
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.cpuSecondsPerMegapixelPerSource = megapixelSources > 0 ? (cpuSeconds() - cpu0) / megapixelSources : 0.0;
    return result;
}

} // namespace vitrine::pipeline::reconstruct
