// ArUco marker detection (markers.h) through OpenCV's contrib aruco module (4.6): the dictionaries by name,
// and detection with sub-pixel corners. ArUco: Garrido-Jurado, Muñoz-Salinas, Madrid-Cuevas and
// Marín-Jiménez 2014, "Automatic generation and detection of highly reliable fiducial markers under
// occlusion" (Pattern Recognition 47(6)).
#include "vitrine/pipeline/reconstruct/markers.h"

#include <opencv2/aruco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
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
            for (auto& quad : corners)
                cv::cornerSubPix(linear, quad, cv::Size(3, 3), cv::Size(-1, -1), cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 0.01));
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
        out.push_back(m);
    }
    return out;
}

} // namespace vitrine::pipeline::reconstruct
