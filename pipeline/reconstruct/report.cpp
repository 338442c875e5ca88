// report.json of `vitrine reconstruct` (docs/reconstruct.md, "report.json").
#include "vitrine/pipeline/reconstruct/dense.h"
#include "vitrine/pipeline/reconstruct/markers.h"
#include "vitrine/pipeline/reconstruct/reconstruct.h"

#include <sstream>

namespace vitrine::pipeline::reconstruct {
namespace {

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') out += '\\', out += char(c);
        else if (c < 0x20) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", c);
            out += b;
        } else out += char(c);
    }
    return out + "\"";
}

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

} // namespace

std::string reconstructReportJson(const ReconstructResult& r, const ReconstructSettings& s, const std::string& note, const DenseResult* dense,
                                  const FuseResult* fuse, size_t meshFaces, const MarkerResult* markers) {
    std::ostringstream o;
    o << "{\n  \"reconstruct\": {\n";
    o << "    \"photos_given\": " << r.photosGiven << ",\n";
    o << "    \"photos_registered\": " << r.photosRegistered << ",\n";
    o << "    \"unregistered\": [";
    for (size_t i = 0; i < r.unregistered.size(); ++i) o << (i ? ", " : "") << quoted(r.unregistered[i]);
    o << "],\n";
    o << "    \"models\": " << r.models << ",\n";
    o << "    \"mean_reprojection_error_px\": " << num(r.model.meanReprojectionError()) << ",\n";
    o << "    \"sparse_points\": " << r.model.points.size() << ",\n";
    o << "    \"mean_track_length\": " << num(r.model.meanTrackLength()) << ",\n";
    o << "    \"photo_size\": [" << r.photoWidth << ", " << r.photoHeight << "],\n";
    if (!r.model.cameras.empty()) {
        const CameraModel& c = r.model.cameras.front();
        o << "    \"camera\": {\"model\": " << quoted(c.model) << ", \"size\": [" << c.width << ", " << c.height << "], \"fx\": " << num(c.fx())
          << ", \"fy\": " << num(c.fy()) << ", \"cx\": " << num(c.cx()) << ", \"cy\": " << num(c.cy()) << "},\n";
    }
    o << "    \"settings\": {\"matcher\": \"" << (s.matcher == Matcher::Exhaustive ? "exhaustive" : "sequential") << "\", \"max_features\": " << s.maxFeatures
      << ", \"camera_model\": " << quoted(s.cameraModel) << ", \"max_image_size\": " << s.maxImageSize << ", \"threads\": " << s.colmap.threads << "},\n";
    o << "    \"seconds\": {";
    double total = 0;
    for (size_t i = 0; i < r.stages.size(); ++i) {
        o << (i ? ", " : "") << quoted(r.stages[i].stage) << ": " << num(r.stages[i].seconds);
        total += r.stages[i].seconds;
    }
    o << (r.stages.empty() ? "" : ", ") << "\"total\": " << num(total) << "}";
    if (dense) {
        o << ",\n    \"dense\": {\"method\": \"vitrine PatchMatch multi-view stereo (docs/mvs.md)\", \"seconds\": " << num(dense->seconds)
          << ", \"cpu_seconds_per_megapixel_per_source\": " << num(dense->cpuSecondsPerMegapixelPerSource) << ", \"photos\": [";
        for (size_t i = 0; i < dense->views.size(); ++i)
            o << (i ? ", " : "") << "{\"image\": " << quoted(dense->views[i].image) << ", \"sources\": " << dense->views[i].sources
              << ", \"coverage\": " << num(dense->views[i].coverage) << "}";
        o << "]}";
    }
    if (fuse) {
        o << ",\n    \"fusion\": {\"fused_points\": " << fuse->fusedPoints << ", \"mesh_faces\": " << meshFaces << ", \"seconds\": {";
        for (size_t i = 0; i < fuse->stages.size(); ++i) o << (i ? ", " : "") << quoted(fuse->stages[i].stage) << ": " << num(fuse->stages[i].seconds);
        o << "}}";
    }
    o << ",\n    \"units\": " << (markers ? "\"mm\"" : "\"structure from motion (arbitrary)\"");
    if (markers) o << ",\n    \"markers\": " << markerReportJson(*markers);
    if (!note.empty()) o << ",\n    \"note\": " << quoted(note);
    o << "\n  }\n}\n";
    return o.str();
}

} // namespace vitrine::pipeline::reconstruct
