// COLMAP's text model (https://colmap.github.io/format.html#text-format), read as untrusted input.
// The reader follows COLMAP's own (src/base/reconstruction.cc, ReadImagesText): comment and blank lines
// are skipped before a record, but an image's second line (its 2D points) is always the next line, empty
// when the image has none.
#include "vitrine/pipeline/reconstruct/workspace.h"

#include "vitrine/atomic_file.h"

#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>

namespace vitrine::pipeline::reconstruct {
namespace {

// Lines of a text file held in memory, with their 1-based numbers, for messages.
class Lines {
public:
    explicit Lines(std::string_view text) : m_text(text) {}
    // The next line (without "\n" or "\r\n"); false at the end.
    bool next(std::string_view* line) {
        if (m_pos >= m_text.size()) return false;
        const size_t end = m_text.find('\n', m_pos);
        const size_t stop = end == std::string_view::npos ? m_text.size() : end;
        *line = m_text.substr(m_pos, stop - m_pos);
        if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
        m_pos = stop + 1;
        ++m_number;
        return true;
    }
    // The next line that is neither blank nor a comment.
    bool nextRecord(std::string_view* line) {
        while (next(line)) {
            const size_t first = line->find_first_not_of(" \t");
            if (first != std::string_view::npos && (*line)[first] != '#') return true;
        }
        return false;
    }
    size_t number() const { return m_number; }

private:
    std::string_view m_text;
    size_t m_pos = 0;
    size_t m_number = 0;
};

std::vector<std::string_view> fields(std::string_view line) {
    std::vector<std::string_view> out;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
    return out;
}

bool toDouble(std::string_view s, double* v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*v);
}
template <typename Int> bool toInt(std::string_view s, Int* v) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), *v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Parameter counts of COLMAP's camera models (src/base/camera_models.h).
int paramCount(const std::string& model) {
    static const std::map<std::string, int> counts{
        {"SIMPLE_PINHOLE", 3}, {"PINHOLE", 4},         {"SIMPLE_RADIAL", 4},        {"RADIAL", 5},
        {"OPENCV", 8},         {"OPENCV_FISHEYE", 8},  {"FULL_OPENCV", 12},         {"FOV", 5},
        {"SIMPLE_RADIAL_FISHEYE", 4}, {"RADIAL_FISHEYE", 5}, {"THIN_PRISM_FISHEYE", 12}};
    auto it = counts.find(model);
    return it == counts.end() ? -1 : it->second;
}

Result<std::string> load(const std::filesystem::path& path, size_t maxBytes) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return makeError(path.string() + ": missing (expected a COLMAP text model file)");
    auto bytes = readFile(path, maxBytes);
    if (!bytes) return bytes.error();
    return std::string(bytes->begin(), bytes->end());
}

std::string at(const std::filesystem::path& path, size_t line) { return path.string() + ":" + std::to_string(line) + ": "; }

Result<std::vector<CameraModel>> readCameras(const std::filesystem::path& path, const ModelReadLimits& lim) {
    auto text = load(path, lim.maxFileBytes);
    if (!text) return text.error();
    Lines lines(*text);
    std::vector<CameraModel> out;
    std::set<std::uint32_t> ids;
    std::string_view line;
    while (lines.nextRecord(&line)) {
        const std::string where = at(path, lines.number());
        const auto f = fields(line);
        if (f.size() < 4) return makeError(where + "expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS...");
        CameraModel c;
        if (!toInt(f[0], &c.id)) return makeError(where + "camera id '" + std::string(f[0]) + "' is not a non-negative integer");
        c.model = std::string(f[1]);
        const int n = paramCount(c.model);
        if (n < 0) return makeError(where + "unknown camera model '" + c.model + "'");
        if (!toInt(f[2], &c.width) || !toInt(f[3], &c.height) || c.width < 1 || c.height < 1 || c.width > 65536 || c.height > 65536)
            return makeError(where + "image size must be two integers in [1, 65536]");
        if (f.size() != size_t(4 + n))
            return makeError(where + c.model + " has " + std::to_string(n) + " parameters; the line has " + std::to_string(f.size() - 4));
        for (size_t i = 4; i < f.size(); ++i) {
            double v;
            if (!toDouble(f[i], &v)) return makeError(where + "parameter " + std::to_string(i - 3) + " '" + std::string(f[i]) + "' is not a finite number");
            c.params.push_back(v);
        }
        if (!(c.fx() > 0) || !(c.fy() > 0)) return makeError(where + "focal length must be positive");
        if (!ids.insert(c.id).second) return makeError(where + "camera " + std::to_string(c.id) + " appears twice");
        if (out.size() >= lim.maxCameras) return makeError(where + "more than " + std::to_string(lim.maxCameras) + " cameras");
        out.push_back(std::move(c));
    }
    return out;
}

Result<std::vector<ModelImage>> readImages(const std::filesystem::path& path, const ModelReadLimits& lim) {
    auto text = load(path, lim.maxFileBytes);
    if (!text) return text.error();
    Lines lines(*text);
    std::vector<ModelImage> out;
    std::set<std::uint32_t> ids;
    std::set<std::string> names;
    std::string_view line;
    while (lines.nextRecord(&line)) {
        const std::string where = at(path, lines.number());
        const auto f = fields(line);
        if (f.size() != 10) return makeError(where + "expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME (10 fields, no spaces in NAME); found " + std::to_string(f.size()));
        ModelImage im;
        if (!toInt(f[0], &im.id)) return makeError(where + "image id '" + std::string(f[0]) + "' is not a non-negative integer");
        double v[7];
        for (int i = 0; i < 7; ++i)
            if (!toDouble(f[size_t(1 + i)], &v[i])) return makeError(where + "pose value '" + std::string(f[size_t(1 + i)]) + "' is not a finite number");
        im.q = {v[0], v[1], v[2], v[3]};
        const double qn = glm::length(im.q);
        if (!(std::abs(qn - 1.0) < 1e-3)) return makeError(where + "the rotation quaternion is not of unit length (|q| = " + std::to_string(qn) + ")");
        im.q /= qn;
        im.R = rotationFromQuaternion(im.q);
        im.t = {v[4], v[5], v[6]};
        if (!toInt(f[8], &im.cameraId)) return makeError(where + "camera id '" + std::string(f[8]) + "' is not a non-negative integer");
        im.name = std::string(f[9]);
        if (!ids.insert(im.id).second) return makeError(where + "image " + std::to_string(im.id) + " appears twice");
        if (!names.insert(im.name).second) return makeError(where + "image name " + im.name + " appears twice");
        if (out.size() >= lim.maxImages) return makeError(where + "more than " + std::to_string(lim.maxImages) + " images");
        if (!lines.next(&line)) return makeError(at(path, lines.number()) + "image " + std::to_string(im.id) + " has no POINTS2D line (file truncated)");
        const std::string where2 = at(path, lines.number());
        const auto p = fields(line);
        if (p.size() % 3 != 0) return makeError(where2 + "POINTS2D must be triples X Y POINT3D_ID; found " + std::to_string(p.size()) + " values");
        if (p.size() / 3 > lim.maxObservationsPerImage) return makeError(where2 + "more than " + std::to_string(lim.maxObservationsPerImage) + " 2D points");
        im.points2D.reserve(p.size() / 3);
        for (size_t i = 0; i < p.size(); i += 3) {
            Observation o;
            if (!toDouble(p[i], &o.xy.x) || !toDouble(p[i + 1], &o.xy.y)) return makeError(where2 + "2D point " + std::to_string(i / 3) + ": coordinates are not finite numbers");
            if (!toInt(p[i + 2], &o.point3D) || o.point3D < -1) return makeError(where2 + "2D point " + std::to_string(i / 3) + ": POINT3D_ID must be -1 or a non-negative integer");
            im.points2D.push_back(o);
        }
        out.push_back(std::move(im));
    }
    return out;
}

Result<std::vector<ModelPoint>> readPoints(const std::filesystem::path& path, const ModelReadLimits& lim) {
    auto text = load(path, lim.maxFileBytes);
    if (!text) return text.error();
    Lines lines(*text);
    std::vector<ModelPoint> out;
    std::string_view line;
    while (lines.nextRecord(&line)) {
        const std::string where = at(path, lines.number());
        const auto f = fields(line);
        if (f.size() < 8 || (f.size() - 8) % 2 != 0) return makeError(where + "expected POINT3D_ID X Y Z R G B ERROR then (IMAGE_ID POINT2D_IDX) pairs");
        ModelPoint p;
        if (!toInt(f[0], &p.id)) return makeError(where + "point id '" + std::string(f[0]) + "' is not a non-negative integer");
        for (int i = 0; i < 3; ++i)
            if (!toDouble(f[size_t(1 + i)], &p.xyz[i])) return makeError(where + "coordinate '" + std::string(f[size_t(1 + i)]) + "' is not a finite number");
        for (int i = 0; i < 3; ++i) {
            int c;
            if (!toInt(f[size_t(4 + i)], &c) || c < 0 || c > 255) return makeError(where + "colour values must be integers in [0, 255]");
            p.rgb[size_t(i)] = std::uint8_t(c);
        }
        if (!toDouble(f[7], &p.error) || p.error < 0) return makeError(where + "reprojection error must be a non-negative number");
        const size_t n = (f.size() - 8) / 2;
        if (n > lim.maxTrackLength) return makeError(where + "track longer than " + std::to_string(lim.maxTrackLength));
        p.track.reserve(n);
        for (size_t i = 8; i < f.size(); i += 2) {
            TrackElement t;
            if (!toInt(f[i], &t.imageId) || !toInt(f[i + 1], &t.point2DIdx)) return makeError(where + "track entries must be non-negative integers");
            p.track.push_back(t);
        }
        if (out.size() >= lim.maxPoints) return makeError(where + "more than " + std::to_string(lim.maxPoints) + " points");
        out.push_back(std::move(p));
    }
    return out;
}

std::string g17(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

// Models with separate fx and fy (params f, f, cx, cy, ...); the others have one f (f, cx, cy, ...).
bool separateFocal(const std::string& model) {
    return model == "PINHOLE" || model == "OPENCV" || model == "OPENCV_FISHEYE" || model == "FULL_OPENCV" || model == "FOV" ||
           model == "THIN_PRISM_FISHEYE";
}
double paramOr0(const std::vector<double>& p, size_t i) { return i < p.size() ? p[i] : 0.0; }

} // namespace

double CameraModel::fx() const { return paramOr0(params, 0); }
double CameraModel::fy() const { return paramOr0(params, separateFocal(model) ? 1 : 0); }
double CameraModel::cx() const { return paramOr0(params, separateFocal(model) ? 2 : 1); }
double CameraModel::cy() const { return paramOr0(params, separateFocal(model) ? 3 : 2); }

const CameraModel* SparseModel::camera(std::uint32_t id) const {
    for (const auto& c : cameras)
        if (c.id == id) return &c;
    return nullptr;
}
const ModelImage* SparseModel::image(std::uint32_t id) const {
    for (const auto& i : images)
        if (i.id == id) return &i;
    return nullptr;
}
const ModelImage* SparseModel::imageNamed(const std::string& name) const {
    for (const auto& i : images)
        if (i.name == name) return &i;
    return nullptr;
}
double SparseModel::meanReprojectionError() const {
    if (points.empty()) return 0.0;
    double s = 0;
    for (const auto& p : points) s += p.error;
    return s / double(points.size());
}
double SparseModel::meanTrackLength() const {
    if (points.empty()) return 0.0;
    double s = 0;
    for (const auto& p : points) s += double(p.track.size());
    return s / double(points.size());
}

glm::dmat3 rotationFromQuaternion(const glm::dvec4& qIn) {
    const glm::dvec4 q = qIn / glm::length(qIn);
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    glm::dmat3 R; // glm is column-major: R[col][row]
    R[0][0] = 1 - 2 * (y * y + z * z), R[1][0] = 2 * (x * y - w * z), R[2][0] = 2 * (x * z + w * y);
    R[0][1] = 2 * (x * y + w * z), R[1][1] = 1 - 2 * (x * x + z * z), R[2][1] = 2 * (y * z - w * x);
    R[0][2] = 2 * (x * z - w * y), R[1][2] = 2 * (y * z + w * x), R[2][2] = 1 - 2 * (x * x + y * y);
    return R;
}

glm::dvec4 quaternionFromRotation(const glm::dmat3& R) {
    // Shepperd's method: the largest of the four squared components sets the branch (stable everywhere).
    auto m = [&](int r, int c) { return R[c][r]; };
    const double tr = m(0, 0) + m(1, 1) + m(2, 2);
    glm::dvec4 q;
    if (tr > 0) {
        const double s = 2 * std::sqrt(1 + tr);
        q = {0.25 * s, (m(2, 1) - m(1, 2)) / s, (m(0, 2) - m(2, 0)) / s, (m(1, 0) - m(0, 1)) / s};
    } else if (m(0, 0) > m(1, 1) && m(0, 0) > m(2, 2)) {
        const double s = 2 * std::sqrt(1 + m(0, 0) - m(1, 1) - m(2, 2));
        q = {(m(2, 1) - m(1, 2)) / s, 0.25 * s, (m(0, 1) + m(1, 0)) / s, (m(0, 2) + m(2, 0)) / s};
    } else if (m(1, 1) > m(2, 2)) {
        const double s = 2 * std::sqrt(1 + m(1, 1) - m(0, 0) - m(2, 2));
        q = {(m(0, 2) - m(2, 0)) / s, (m(0, 1) + m(1, 0)) / s, 0.25 * s, (m(1, 2) + m(2, 1)) / s};
    } else {
        const double s = 2 * std::sqrt(1 + m(2, 2) - m(0, 0) - m(1, 1));
        q = {(m(1, 0) - m(0, 1)) / s, (m(0, 2) + m(2, 0)) / s, (m(1, 2) + m(2, 1)) / s, 0.25 * s};
    }
    if (q[0] < 0) q = -q;
    return q / glm::length(q);
}

Result<SparseModel> readTextModel(const std::filesystem::path& dir, const ModelReadLimits& limits) {
    SparseModel m;
    auto cams = readCameras(dir / "cameras.txt", limits);
    if (!cams) return cams.error();
    auto imgs = readImages(dir / "images.txt", limits);
    if (!imgs) return imgs.error();
    auto pts = readPoints(dir / "points3D.txt", limits);
    if (!pts) return pts.error();
    m.cameras = std::move(*cams), m.images = std::move(*imgs), m.points = std::move(*pts);

    std::unordered_map<std::uint32_t, const CameraModel*> cameraById;
    for (const auto& c : m.cameras) cameraById[c.id] = &c;
    std::unordered_map<std::uint32_t, const ModelImage*> imageById;
    for (const auto& im : m.images) {
        if (!cameraById.count(im.cameraId))
            return makeError((dir / "images.txt").string() + ": image " + im.name + " names camera " + std::to_string(im.cameraId) +
                             ", which cameras.txt does not have");
        imageById[im.id] = &im;
    }
    std::unordered_map<std::uint64_t, size_t> pointIndex;
    const std::string pointsFile = (dir / "points3D.txt").string();
    for (size_t i = 0; i < m.points.size(); ++i) {
        const auto& p = m.points[i];
        if (!pointIndex.emplace(p.id, i).second) return makeError(pointsFile + ": point " + std::to_string(p.id) + " appears twice");
        for (const auto& t : p.track) {
            auto it = imageById.find(t.imageId);
            if (it == imageById.end())
                return makeError(pointsFile + ": point " + std::to_string(p.id) + "'s track names image " + std::to_string(t.imageId) + ", which images.txt does not have");
            const auto& obs = it->second->points2D;
            if (t.point2DIdx >= obs.size())
                return makeError(pointsFile + ": point " + std::to_string(p.id) + "'s track names 2D point " + std::to_string(t.point2DIdx) + " of image " +
                                 it->second->name + ", which has " + std::to_string(obs.size()));
            if (obs[t.point2DIdx].point3D != std::int64_t(p.id))
                return makeError(pointsFile + ": point " + std::to_string(p.id) + "'s track names 2D point " + std::to_string(t.point2DIdx) + " of image " +
                                 it->second->name + ", which images.txt gives to point " + std::to_string(obs[t.point2DIdx].point3D));
        }
    }
    for (const auto& im : m.images)
        for (size_t k = 0; k < im.points2D.size(); ++k)
            if (im.points2D[k].point3D >= 0 && !pointIndex.count(std::uint64_t(im.points2D[k].point3D)))
                return makeError((dir / "images.txt").string() + ": image " + im.name + "'s 2D point " + std::to_string(k) + " names point " +
                                 std::to_string(im.points2D[k].point3D) + ", which points3D.txt does not have");
    return m;
}

Result<void> writeTextModel(const std::filesystem::path& dir, const SparseModel& model) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return makeError(dir.string() + ": cannot create the folder: " + ec.message());
    std::ostringstream cams, imgs, pts;
    cams << "# Camera list with one line of data per camera:\n#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n# Number of cameras: " << model.cameras.size() << "\n";
    for (const auto& c : model.cameras) {
        cams << c.id << ' ' << c.model << ' ' << c.width << ' ' << c.height;
        for (double p : c.params) cams << ' ' << g17(p);
        cams << '\n';
    }
    imgs << "# Image list with two lines of data per image:\n#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
         << "# Number of images: " << model.images.size() << "\n";
    for (const auto& im : model.images) {
        if (im.name.empty() || im.name.find_first_of(" \t\r\n") != std::string::npos)
            return makeError((dir / "images.txt").string() + ": image name '" + im.name + "' is empty or has white space (COLMAP's text format cannot hold it)");
        const glm::dvec4 q = im.q / glm::length(im.q);
        imgs << im.id << ' ' << g17(q[0]) << ' ' << g17(q[1]) << ' ' << g17(q[2]) << ' ' << g17(q[3]) << ' ' << g17(im.t.x) << ' ' << g17(im.t.y) << ' '
             << g17(im.t.z) << ' ' << im.cameraId << ' ' << im.name << '\n';
        for (size_t k = 0; k < im.points2D.size(); ++k)
            imgs << (k ? " " : "") << g17(im.points2D[k].xy.x) << ' ' << g17(im.points2D[k].xy.y) << ' ' << im.points2D[k].point3D;
        imgs << '\n';
    }
    pts << "# 3D point list with one line of data per point:\n#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
        << "# Number of points: " << model.points.size() << "\n";
    for (const auto& p : model.points) {
        pts << p.id << ' ' << g17(p.xyz.x) << ' ' << g17(p.xyz.y) << ' ' << g17(p.xyz.z) << ' ' << int(p.rgb[0]) << ' ' << int(p.rgb[1]) << ' '
            << int(p.rgb[2]) << ' ' << g17(p.error);
        for (const auto& t : p.track) pts << ' ' << t.imageId << ' ' << t.point2DIdx;
        pts << '\n';
    }
    if (auto w = writeFileAtomically(dir / "cameras.txt", std::string_view(cams.str())); !w) return w;
    if (auto w = writeFileAtomically(dir / "images.txt", std::string_view(imgs.str())); !w) return w;
    return writeFileAtomically(dir / "points3D.txt", std::string_view(pts.str()));
}

} // namespace vitrine::pipeline::reconstruct
