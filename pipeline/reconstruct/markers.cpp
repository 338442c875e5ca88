// Scale and orientation from ArUco markers (markers.h; docs/reconstruct.md, "Markers"): detection in
// every undistorted photo, triangulation with the structure from motion's cameras, the scale from the
// markers' known side or a known distance, and the turntable plane.
#include "vitrine/pipeline/reconstruct/markers.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace vitrine::pipeline::reconstruct {
namespace {

namespace fs = std::filesystem;

Eigen::Vector3d E(const glm::dvec3& v) { return {v.x, v.y, v.z}; }
glm::dvec3 G(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::optional<glm::dvec3> centreOf(const MarkerFigures& m) {
    glm::dvec3 c(0.0);
    for (const auto& k : m.corners) {
        if (!k) return std::nullopt;
        c += *k / 4.0;
    }
    return c;
}

std::string describe(const MarkerSpec& spec) {
    char b[64];
    std::snprintf(b, sizeof b, "%g mm", spec.sizeMm);
    return "ArUco markers of dictionary " + spec.dictionary + (spec.sizeMm > 0 ? std::string(" (") + b + ")" : std::string());
}

} // namespace

Result<MarkerResult> scaleFromMarkers(const fs::path& ws, const MarkerSettings& settings, const ProgressFn& progress) {
    auto dict = arucoDictionary(settings.spec.dictionary);
    if (!dict) return dict.error();
    auto model = readTextModel(ws / "sparse");
    if (!model) return model.error();
    std::vector<std::vector<DetectedMarker>> detections;
    for (size_t i = 0; i < model->images.size(); ++i) {
        auto found = detectArucoMarkers(ws / "images" / model->images[i].name, *dict);
        if (!found) return found.error();
        detections.push_back(std::move(*found));
        if (progress) progress("markers: detecting", double(i + 1) / double(model->images.size()));
    }
    return scaleFromDetections(*model, detections, settings, (ws / "sparse" / "cameras.txt").string());
}

Result<MarkerResult> scaleFromDetections(const SparseModel& model, const std::vector<std::vector<DetectedMarker>>& detections, const MarkerSettings& settings,
                                         const std::string& cameraFile) {
    if (detections.size() != model.images.size()) return makeError("markers: one list of detections per image is needed");
    MarkerResult r;
    r.dictionary = settings.spec.dictionary;
    r.sizeMm = settings.spec.sizeMm;
    r.photosSearched = detections.size();
    // Observations per (marker id, corner).
    std::map<std::pair<int, int>, std::vector<PixelObservation>> observations;
    std::map<int, std::vector<std::string>> photosOf;
    std::map<int, double> borderFraction;
    for (size_t i = 0; i < model.images.size(); ++i) {
        const ModelImage& im = model.images[i];
        const CameraModel* cam = model.camera(im.cameraId);
        if (!cam || (cam->model != "PINHOLE" && cam->model != "SIMPLE_PINHOLE"))
            return makeError(cameraFile + ": the camera of " + im.name + " is not a pinhole one (the workspace must be undistorted)");
        PinholeView view{cam->fx(), cam->fy(), cam->cx(), cam->cy(), im.R, im.t};
        std::set<int> seen;
        for (const auto& m : detections[i]) {
            if (!seen.insert(m.id).second) continue; // an id twice in one photo: keep the first (a sheet has each once)
            photosOf[m.id].push_back(im.name);
            ++r.detections;
            for (int k = 0; k < 4; ++k) observations[{m.id, k}].push_back({view, m.corners[size_t(k)]});
            if (m.borderFraction > 0) {
                borderFraction[m.id] = m.borderFraction;
                for (int k = 0; k < 4; ++k) observations[{m.id, 4 + k}].push_back({view, m.borderCorners[size_t(k)]});
            }
        }
        if (!detections[i].empty()) ++r.photosWithMarkers;
    }
    if (r.detections == 0)
        return makeError("no " + describe(settings.spec) + " found in the " + std::to_string(r.photosSearched) + " photos");

    // Triangulation of every corner seen in enough photos.
    double sum2 = 0;
    size_t kept = 0;
    for (const auto& [id, photos] : photosOf) {
        MarkerFigures f;
        f.id = id;
        f.photos = photos;
        for (int k = 0; k < 4; ++k) {
            const auto& obs = observations[{id, k}];
            if (int(obs.size()) < settings.minPhotosPerCorner) continue;
            auto p = triangulatePoint(obs, settings.triangulation);
            if (!p) {
                ++r.cornersRejected;
                continue;
            }
            f.corners[size_t(k)] = p->X;
            ++r.cornersTriangulated;
            r.observationsRejected += p->rejected;
            sum2 += p->rmsPx * p->rmsPx * double(p->used);
            kept += p->used;
        }
        // The border's centre square, where photos measured it (marker_detect.cpp).
        for (int k = 0; k < 4; ++k) {
            const auto& obs = observations[{id, 4 + k}];
            if (int(obs.size()) < settings.minPhotosPerCorner) continue;
            if (auto p = triangulatePoint(obs, settings.triangulation)) f.borderCorners[size_t(k)] = p->X;
        }
        f.borderFraction = borderFraction.count(id) ? borderFraction[id] : 0.0;
        r.markers.push_back(std::move(f));
    }
    r.cornerReprojectionRmsPx = kept ? std::sqrt(sum2 / double(kept)) : 0.0;
    if (r.cornersTriangulated < 4)
        return makeError(std::to_string(r.detections) + " " + describe(settings.spec) + " found, but only " + std::to_string(r.cornersTriangulated) +
                         " corners could be triangulated (each needs two photos that agree within " +
                         std::to_string(settings.triangulation.maxReprojectionPx).substr(0, 4) + " px); a plane needs 4");

    // Scale from the markers' sides: each complete marker has four edges of SIZE mm, and its border's
    // centre square four of borderFraction x SIZE, which the edges' bias does not shorten; that square is
    // used where all four of its corners were triangulated.
    std::vector<double> lengths, known; // measured (model units) and true (mm), per edge
    if (settings.spec.sizeMm > 0)
        for (const auto& m : r.markers) {
            const bool border = m.borderFraction > 0 && m.borderCorners[0] && m.borderCorners[1] && m.borderCorners[2] && m.borderCorners[3];
            if (!border && !centreOf(m)) continue;
            const auto& c = border ? m.borderCorners : m.corners;
            for (int k = 0; k < 4; ++k) {
                lengths.push_back(glm::length(*c[size_t(k)] - *c[size_t((k + 1) % 4)]));
                known.push_back(settings.spec.sizeMm * (border ? m.borderFraction : 1.0));
            }
            r.edgesFromBorder += border ? 4 : 0;
        }
    if (!lengths.empty()) {
        std::vector<double> ratios;
        for (size_t i = 0; i < lengths.size(); ++i) ratios.push_back(known[i] / lengths[i]);
        r.sizeScale = median(ratios);
    }
    // Scale from the known distance between two markers' centres.
    if (settings.distance) {
        const KnownDistance& d = *settings.distance;
        std::optional<glm::dvec3> ca, cb;
        for (const auto& m : r.markers) {
            if (m.id == d.a) ca = centreOf(m);
            if (m.id == d.b) cb = centreOf(m);
        }
        auto missing = [&](int id) {
            bool seen = false;
            for (const auto& m : r.markers) seen |= m.id == id;
            return "marker " + std::to_string(id) + (seen ? " was detected, but not all its corners could be triangulated" : " was not detected");
        };
        if (!ca) r.distanceProblem = "--scale: " + missing(d.a);
        else if (!cb) r.distanceProblem = "--scale: " + missing(d.b);
        else {
            const double len = glm::length(*ca - *cb);
            r.distanceScale = d.mm / len;
            if (r.sizeScale) r.distanceMeasuredWithSizeScaleMm = len * *r.sizeScale;
        }
    }
    if (r.distanceScale) {
        r.scale = *r.distanceScale;
        r.scaleSource = "--scale " + std::to_string(settings.distance->a) + ":" + std::to_string(settings.distance->b);
    } else if (r.sizeScale) {
        r.scale = *r.sizeScale;
        r.scaleSource = "marker size";
    } else {
        std::string why = settings.spec.sizeMm > 0 ? "no marker had all four corners triangulated" : "the marker size is not given (aruco:DICT:SIZE_MM)";
        if (!r.distanceProblem.empty()) why += "; " + r.distanceProblem;
        else if (!settings.distance) why += " and no --scale A:B=MM was given";
        return makeError(std::to_string(r.detections) + " " + describe(settings.spec) + " found, but no scale: " + why);
    }
    r.edges = lengths.size();
    double e2 = 0;
    for (size_t i = 0; i < lengths.size(); ++i) {
        const double rel = (r.scale * lengths[i] - known[i]) / known[i];
        e2 += rel * rel;
        r.edgeResidualMaxPercent = std::max(r.edgeResidualMaxPercent, 100 * std::abs(rel));
    }
    r.edgeResidualRmsPercent = lengths.empty() ? 0 : 100 * std::sqrt(e2 / double(lengths.size()));

    // The plane through all corners (least squares: the centroid and the singular vector of the smallest
    // singular value), its normal towards the cameras.
    std::vector<Eigen::Vector3d> pts;
    for (const auto& m : r.markers)
        for (const auto& k : m.corners)
            if (k) pts.push_back(E(*k));
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& p : pts) centroid += p / double(pts.size());
    Eigen::MatrixXd M(pts.size(), 3);
    for (size_t i = 0; i < pts.size(); ++i) M.row(Eigen::Index(i)) = (pts[i] - centroid).transpose();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeThinV);
    if (svd.singularValues()(1) < 1e-9 * svd.singularValues()(0))
        return makeError("the triangulated marker corners lie on one line: no plane (spread the markers around the object)");
    Eigen::Vector3d n = svd.matrixV().col(2).normalized();
    int above = 0;
    for (const auto& im : model.images) above += (E(im.centre()) - centroid).dot(n) > 0 ? 1 : -1;
    if (above < 0) n = -n;
    r.planeRmsMm = r.scale * svd.singularValues()(2) / std::sqrt(double(pts.size()));
    r.upInModel = G(n);

    // +X: the top and bottom edges (corner 0 to 1, 3 to 2) of the lowest-numbered marker with them, laid
    // into the plane, averaged with those of every other marker whose edges point the same way within 5
    // degrees (markers printed upright on one sheet all do; markers laid out one by one need not).
    auto edgeDirection = [&](const MarkerFigures& m) -> std::optional<Eigen::Vector3d> {
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        if (m.corners[0] && m.corners[1]) d += E(*m.corners[1] - *m.corners[0]);
        if (m.corners[3] && m.corners[2]) d += E(*m.corners[2] - *m.corners[3]);
        d -= d.dot(n) * n;
        if (d.norm() < 1e-12) return std::nullopt;
        return d.normalized();
    };
    Eigen::Vector3d x = svd.matrixV().col(0);
    std::optional<Eigen::Vector3d> reference;
    for (const auto& m : r.markers)
        if ((reference = edgeDirection(m))) break;
    if (reference) {
        x = Eigen::Vector3d::Zero();
        for (const auto& m : r.markers)
            if (auto d = edgeDirection(m); d && d->dot(*reference) > std::cos(5.0 * 3.14159265358979323846 / 180.0)) x += *d, ++r.markersAlongX;
    }
    x = (x - x.dot(n) * n).normalized();
    const Eigen::Vector3d z = x.cross(n);

    // The origin: on the plane under the object's centre, the median of the sparse points that stand
    // clearly above the plane (not the turntable's texture); else where the cameras' optical axes meet
    // (a photographer centres the object); else the markers' centroid.
    const double minHeight = std::max(2.0, 3.0 * r.planeRmsMm) / r.scale; // model units
    std::vector<double> ox, oz;
    for (const auto& p : model.points) {
        const Eigen::Vector3d d = E(p.xyz) - centroid;
        if (d.dot(n) > minHeight) ox.push_back(d.dot(x)), oz.push_back(d.dot(z));
    }
    Eigen::Vector3d origin = centroid;
    if (ox.size() >= 20) {
        origin = centroid + median(ox) * x + median(oz) * z;
        r.originFrom = "object points";
    } else {
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        for (const auto& im : model.images) {
            const Eigen::Vector3d axis = E(glm::transpose(im.R) * glm::dvec3(0, 0, 1)).normalized();
            const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - axis * axis.transpose();
            A += P, b += P * E(im.centre());
        }
        Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
        if (model.images.size() >= 2 && lu.rank() == 3) {
            const Eigen::Vector3d c = lu.solve(b) - centroid;
            origin = centroid + c.dot(x) * x + c.dot(z) * z;
            r.originFrom = "camera axes";
        } else r.originFrom = "markers";
    }

    // x' = s A (x - origin), A's rows the frame's axes.
    glm::dmat3 A;
    for (int c = 0; c < 3; ++c) {
        A[c][0] = x(c);
        A[c][1] = n(c);
        A[c][2] = z(c);
    }
    r.toMarkerFrame.scale = r.scale;
    r.toMarkerFrame.rotation = A;
    r.toMarkerFrame.translation = -r.scale * (A * G(origin));
    return r;
}

std::string markerReportJson(const MarkerResult& r) {
    auto num = [](double v) {
        char b[32];
        std::snprintf(b, sizeof b, "%.6g", v);
        return std::string(b);
    };
    auto quoted = [](const std::string& s) {
        std::string o = "\"";
        for (char c : s) o += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
        return o + "\"";
    };
    std::ostringstream o;
    o << "{\"dictionary\": " << quoted(r.dictionary) << ", \"size_mm\": " << num(r.sizeMm) << ", \"photos_searched\": " << r.photosSearched
      << ", \"photos_with_markers\": " << r.photosWithMarkers << ", \"detections\": " << r.detections << ",\n      \"detected\": [";
    for (size_t i = 0; i < r.markers.size(); ++i) {
        int corners = 0;
        for (const auto& k : r.markers[i].corners) corners += k ? 1 : 0;
        o << (i ? ", " : "") << "{\"id\": " << r.markers[i].id << ", \"photos\": " << r.markers[i].photos.size() << ", \"corners\": " << corners << "}";
    }
    o << "],\n      \"corners_triangulated\": " << r.cornersTriangulated << ", \"corners_rejected\": " << r.cornersRejected
      << ", \"observations_rejected\": " << r.observationsRejected << ", \"corner_reprojection_rms_px\": " << num(r.cornerReprojectionRmsPx)
      << ",\n      \"scale_mm_per_unit\": " << num(r.scale) << ", \"scale_source\": " << quoted(r.scaleSource) << ", \"edges\": " << r.edges << ", \"edges_from_border_centre\": " << r.edgesFromBorder
      << ", \"edge_residual_rms_percent\": " << num(r.edgeResidualRmsPercent) << ", \"edge_residual_max_percent\": " << num(r.edgeResidualMaxPercent);
    if (r.sizeScale) o << ", \"size_scale\": " << num(*r.sizeScale);
    if (r.distanceScale) o << ", \"distance_scale\": " << num(*r.distanceScale);
    if (r.sizeScale && r.distanceScale) o << ", \"distance_by_size_scale_mm\": " << num(r.distanceMeasuredWithSizeScaleMm);
    if (!r.distanceProblem.empty()) o << ", \"distance_problem\": " << quoted(r.distanceProblem);
    o << ",\n      \"plane_rms_mm\": " << num(r.planeRmsMm) << ", \"up_in_sfm_frame\": [" << num(r.upInModel.x) << ", " << num(r.upInModel.y) << ", "
      << num(r.upInModel.z) << "], \"origin_from\": " << quoted(r.originFrom) << ", \"markers_along_x\": " << r.markersAlongX
      << ", \"frame\": \"mm; +Y the marker plane's normal towards the cameras; origin on the plane under the object; +X along the lowest-numbered marker's top edge\"}";
    return o.str();
}

} // namespace vitrine::pipeline::reconstruct
