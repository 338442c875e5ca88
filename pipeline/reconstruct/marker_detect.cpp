// ArUco marker detection (markers.h) through OpenCV's contrib aruco module (4.6): the dictionaries by name,
// and detection with sub-pixel corners. ArUco: Garrido-Jurado, Muñoz-Salinas, Madrid-Cuevas and
// Marín-Jiménez 2014, "Automatic generation and detection of highly reliable fiducial markers under
// occlusion" (Pattern Recognition 47(6)).
#include "vitrine/pipeline/reconstruct/markers.h"

#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <optional>
#include <utility>

namespace vitrine::pipeline::reconstruct {
namespace {

const std::vector<std::pair<std::string, int>>& dictionaries() {
    static const std::vector<std::pair<std::string, int>> d{
        {"4X4_50", cv::aruco::DICT_4X4_50},     {"4X4_100", cv::aruco::DICT_4X4_100},   {"4X4_250", cv::aruco::DICT_4X4_250},
        {"4X4_1000", cv::aruco::DICT_4X4_1000}, {"5X5_50", cv::aruco::DICT_5X5_50},     {"5X5_100", cv::aruco::DICT_5X5_100},
        {"5X5_250", cv::aruco::DICT_5X5_250},   {"5X5_1000", cv::aruco::DICT_5X5_1000}, {"6X6_50", cv::aruco::DICT_6X6_50},
        {"6X6_100", cv::aruco::DICT_6X6_100},   {"6X6_250", cv::aruco::DICT_6X6_250},   {"6X6_1000", cv::aruco::DICT_6X6_1000},
        {"7X7_50", cv::aruco::DICT_7X7_50},     {"7X7_100", cv::aruco::DICT_7X7_100},   {"7X7_250", cv::aruco::DICT_7X7_250},
        {"7X7_1000", cv::aruco::DICT_7X7_1000}, {"ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
        {"APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5}, {"APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
        {"APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10}, {"APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11}};
    return d;
}

float bilinear(const cv::Mat& img, double x, double y) {
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    if (x0 < 0 || y0 < 0 || x0 + 1 >= img.cols || y0 + 1 >= img.rows) return NAN;
    const float fx = float(x - x0), fy = float(y - y0);
    const float* r0 = img.ptr<float>(y0);
    const float* r1 = img.ptr<float>(y0 + 1);
    return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

// Where the profile through p along the unit direction n (from p - reach n to p + reach n) crosses
// halfway between its two ends' levels, as the signed offset along n; the crossing nearest p where there
// are several; NaN without contrast (under 0.05 in linear light) or outside the image.
double halfCrossing(const cv::Mat& linear, const cv::Point2d& p, const cv::Point2d& n, double reach) {
    constexpr int steps = 32;
    std::array<float, steps + 1> prof;
    for (int j = 0; j <= steps; ++j) {
        const cv::Point2d q = p + (-reach + 2 * reach * j / steps) * n;
        prof[size_t(j)] = bilinear(linear, q.x, q.y);
        if (!std::isfinite(prof[size_t(j)])) return NAN;
    }
    const float lo = prof.front(), hi = prof.back(), mid = 0.5f * (lo + hi);
    if (!(std::abs(hi - lo) > 0.05f)) return NAN; // no contrast: occluded or washed out
    double best = NAN;
    for (int j = 0; j < steps; ++j)
        if ((prof[size_t(j)] - mid) * (prof[size_t(j + 1)] - mid) <= 0 && prof[size_t(j + 1)] != prof[size_t(j)]) {
            const double f = j + (mid - prof[size_t(j)]) / (prof[size_t(j + 1)] - prof[size_t(j)]);
            if (!std::isfinite(best) || std::abs(f - steps / 2.0) < std::abs(best - steps / 2.0)) best = f;
        }
    return std::isfinite(best) ? -reach + 2 * reach * best / steps : NAN;
}

// The marker's corners as the intersections of its four sides, each side a line fitted (total least
// squares) through sub-pixel edge points: along the middle 70 % of the side, the place on a profile
// across the edge where the linear intensity crosses halfway between the black border and the white
// margin. A straight edge blurred by a symmetric point spread crosses that level exactly at the edge in
// linear light, and the corners' rounding by the blur does not enter. OpenCV coordinates (pixel centres
// at integers). Returns false (corners unchanged) where a side has too few edge points.
bool refineBySides(const cv::Mat& linear, std::vector<cv::Point2f>& quad) {
    if (quad.size() != 4) return false;
    cv::Point2d centre(0, 0);
    for (const auto& p : quad) centre += cv::Point2d(p) / 4.0;
    std::array<cv::Vec3d, 4> lines; // a x + b y = c with (a, b) unit
    for (int k = 0; k < 4; ++k) {
        const cv::Point2d a = quad[size_t(k)], b = quad[size_t((k + 1) % 4)];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        if (len < 8) return false;
        cv::Point2d t = (b - a) / len, n(-t.y, t.x);
        if ((0.5 * (a + b) - centre).dot(n) < 0) n = -n; // outwards
        // The profile reaches half a border cell (1/12 of the side for 4X4) inwards and as far into the margin.
        const double reach = std::clamp(len / 12.0, 1.5, 6.0);
        std::vector<cv::Point2d> pts;
        const int samples = std::max(8, int(len));
        for (int i = 0; i < samples; ++i) {
            const cv::Point2d p = a + (0.15 + 0.7 * (i + 0.5) / samples) * len * t;
            const double off = halfCrossing(linear, p, n, reach);
            if (std::isfinite(off)) pts.push_back(p + off * n);
        }
        if (pts.size() < 6) return false;
        cv::Vec4f line;
        std::vector<cv::Point2f> fp(pts.begin(), pts.end());
        cv::fitLine(fp, line, cv::DIST_L2, 0, 0.01, 0.01);
        const double la = -line[1], lb = line[0];
        lines[size_t(k)] = {la, lb, la * line[2] + lb * line[3]};
    }
    std::vector<cv::Point2f> out(4);
    for (int k = 0; k < 4; ++k) {
        // Corner k is where side k-1 (from corner k-1 to k) meets side k.
        const cv::Vec3d& l1 = lines[size_t((k + 3) % 4)];
        const cv::Vec3d& l2 = lines[size_t(k)];
        const double det = l1[0] * l2[1] - l1[1] * l2[0];
        if (std::abs(det) < 1e-6) return false;
        out[size_t(k)] = cv::Point2f(float((l1[2] * l2[1] - l1[1] * l2[2]) / det), float((l1[0] * l2[2] - l1[2] * l2[0]) / det));
        if (cv::norm(cv::Point2d(out[size_t(k)]) - cv::Point2d(quad[size_t(k)])) > 3.0) return false; // not the same corner
    }
    quad = out;
    return true;
}

// The square through the middle of the marker's black border (cells: the marker's side in cells, its code
// and the one-cell border; bits: the code as drawn, 255 for white): each side's border is crossed twice,
// by the outer edge (white margin to black) and, where the code cell next to it is white, by its inner
// edge (black to white). Any blur or tone curve that moves edges by the same amount towards the white (or
// the black) side moves these two towards each other, and their middle stays: the border's centre lines
// form a square of side (cells - 1) / cells x SIZE whatever the edges' bias, which the side of the outer
// square (quad, from refineBySides) keeps. Returns false where a side has fewer than 3 inner edge points.
bool borderCentreSquare(const cv::Mat& linear, const std::vector<cv::Point2f>& quad, const cv::Mat& bits, int cells, std::array<cv::Point2d, 4>& centre) {
    std::vector<cv::Point2f> unit{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const cv::Mat H = cv::getPerspectiveTransform(unit, quad);
    auto map = [&](double u, double v) {
        const double* h = H.ptr<double>(0);
        const double w = h[6] * u + h[7] * v + h[8];
        return cv::Point2d((h[0] * u + h[1] * v + h[2]) / w, (h[3] * u + h[4] * v + h[5]) / w);
    };
    cv::Point2d mid(0, 0);
    for (const auto& p : quad) mid += cv::Point2d(p) / 4.0;
    std::array<cv::Vec3d, 4> lines;
    const double c1 = 1.0 / cells;
    for (int k = 0; k < 4; ++k) {
        const cv::Point2d a = quad[size_t(k)], b = quad[size_t((k + 1) % 4)];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        const cv::Point2d t = (b - a) / len;
        cv::Point2d n(-t.y, t.x);
        if ((0.5 * (a + b) - mid).dot(n) < 0) n = -n; // outwards
        const double c = n.dot(a);                   // the outer side: n . x = c
        std::vector<double> inner;                   // n . x - c of the inner edge's points (negative)
        for (int i = 1; i < cells - 1; ++i) {
            // The code cell next to the border along side k, and where the inner edge runs in (u, v).
            int row, col;
            double u0, v0, du, dv;
            switch (k) {
            case 0: row = 1, col = i, u0 = i * c1, v0 = c1, du = c1, dv = 0; break;                      // top, left to right
            case 1: row = i, col = cells - 2, u0 = 1 - c1, v0 = i * c1, du = 0, dv = c1; break;          // right, top to bottom
            case 2: row = cells - 2, col = cells - 1 - i, u0 = (cells - i) * c1, v0 = 1 - c1, du = -c1, dv = 0; break; // bottom, right to left
            default: row = cells - 1 - i, col = 1, u0 = c1, v0 = (cells - i) * c1, du = 0, dv = -c1; break; // left, bottom to top
            }
            if (!bits.at<unsigned char>(row, col)) continue;
            for (double f : {0.3, 0.5, 0.7}) {
                const cv::Point2d p = map(u0 + f * du, v0 + f * dv);
                const double reach = std::max(0.4 * len / cells, 1.0);
                const double off = halfCrossing(linear, p, n, reach);
                if (std::isfinite(off)) inner.push_back(n.dot(p + off * n) - c);
            }
        }
        if (inner.size() < 3) return false;
        std::nth_element(inner.begin(), inner.begin() + std::ptrdiff_t(inner.size() / 2), inner.end());
        const double d = inner[inner.size() / 2];
        if (!(d < -0.25 * len / cells && d > -2.0 * len / cells)) return false; // not the border's inner edge
        lines[size_t(k)] = {n.x, n.y, c + 0.5 * d};
    }
    for (int k = 0; k < 4; ++k) {
        const cv::Vec3d& l1 = lines[size_t((k + 3) % 4)];
        const cv::Vec3d& l2 = lines[size_t(k)];
        const double det = l1[0] * l2[1] - l1[1] * l2[0];
        if (std::abs(det) < 1e-6) return false;
        centre[size_t(k)] = cv::Point2d((l1[2] * l2[1] - l1[1] * l2[2]) / det, (l1[0] * l2[2] - l1[2] * l2[0]) / det);
    }
    return true;
}

} // namespace

const std::vector<std::string>& arucoDictionaryNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const auto& [name, id] : dictionaries()) n.push_back(name);
        return n;
    }();
    return names;
}

Result<int> arucoDictionary(const std::string& name) {
    for (const auto& [n, id] : dictionaries())
        if (n == name) return id;
    std::string valid;
    for (const auto& n : arucoDictionaryNames()) valid += (valid.empty() ? "" : ", ") + n;
    return makeError("unknown ArUco dictionary '" + name + "'; valid: " + valid);
}

Result<std::vector<DetectedMarker>> detectArucoMarkers(const std::filesystem::path& image, int dictionary) {
    cv::Mat grey;
    try {
        grey = cv::imread(image.string(), cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception& e) {
        return makeError(image.string() + ": cannot read the image: " + e.what());
    }
    if (grey.empty()) return makeError(image.string() + ": cannot read the image");
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    std::vector<std::optional<std::array<cv::Point2d, 4>>> centres;
    int cells = 0;
    try {
        auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::PREDEFINED_DICTIONARY_NAME(dictionary));
        auto params = cv::aruco::DetectorParameters::create();
        params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_NONE;
        cv::aruco::detectMarkers(grey, dict, corners, ids, params);
        // Sub-pixel corners (cv::cornerSubPix) on the image decoded to linear light (IEC 61966-2-1): a
        // blurred edge is symmetric in linear light, but the sRGB curve lifts its dark side, so corners
        // refined on the encoded values sit inside the black square (measured on the rendered test photos:
        // 0.7 px, a marker 1.8 % too small).
        if (!ids.empty()) {
            cv::Mat lut(1, 256, CV_32F);
            for (int v = 0; v < 256; ++v) {
                const float c = float(v) / 255.0f;
                lut.at<float>(0, v) = c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
            }
            cv::Mat linear;
            cv::LUT(grey, lut, linear);
            cells = dict->markerSize + 2;
            for (size_t i = 0; i < corners.size() && i < ids.size(); ++i) {
                auto& quad = corners[i];
                cv::cornerSubPix(linear, quad, cv::Size(3, 3), cv::Size(-1, -1), cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 0.01));
                centres.emplace_back();
                if (!refineBySides(linear, quad)) continue;
                cv::Mat bits;
                dict->drawMarker(ids[i], cells, bits, 1);
                std::array<cv::Point2d, 4> c;
                if (borderCentreSquare(linear, quad, bits, cells, c)) centres.back() = c;
            }
        }
    } catch (const cv::Exception& e) {
        return makeError(image.string() + ": marker detection failed: " + e.what());
    }
    std::vector<DetectedMarker> out;
    for (size_t i = 0; i < ids.size() && i < corners.size(); ++i) {
        if (corners[i].size() != 4) continue;
        DetectedMarker m;
        m.id = ids[i];
        // OpenCV puts the centre of pixel (0, 0) at (0, 0), COLMAP its top-left corner: +0.5 px.
        for (int k = 0; k < 4; ++k) m.corners[size_t(k)] = glm::dvec2(corners[i][size_t(k)].x + 0.5, corners[i][size_t(k)].y + 0.5);
        if (i < centres.size() && centres[i]) {
            m.borderFraction = double(cells - 1) / double(cells);
            for (int k = 0; k < 4; ++k) m.borderCorners[size_t(k)] = glm::dvec2((*centres[i])[size_t(k)].x + 0.5, (*centres[i])[size_t(k)].y + 0.5);
        }
        out.push_back(m);
    }
    return out;
}

} // namespace vitrine::pipeline::reconstruct
