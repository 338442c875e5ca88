#pragma once
// Scale and orientation of a reconstruction from printed ArUco markers (docs/reconstruct.md, "Markers"):
// the markers are detected in the workspace's undistorted photos (OpenCV's aruco module; Garrido-Jurado
// et al. 2014, "Automatic generation and detection of highly reliable fiducial markers under occlusion"),
// each corner seen in two or more photos is triangulated with the structure from motion's cameras, and
// the markers' known side (or a known distance between two markers' centres) gives the scale; a plane
// through all corners gives the turntable and the up axis.
//
// The marker frame (the frame every file of a scaled reconstruction is in): millimetres; +Y is the
// turntable's normal, pointing to the side the cameras are on (glTF's and the renderer's +Y up); the
// origin lies on the marker plane, under the object's centre; +X is the direction of the top edge
// (corner 0 to corner 1) of the lowest-numbered marker found, laid into the plane (averaged over the
// markers that point the same way, as on one sheet); +Z = X x Y (towards the sheet's bottom edge when the
// markers are printed upright on one sheet).
#include "vitrine/pipeline/progress.h"
#include "vitrine/pipeline/reconstruct/workspace.h"
#include "vitrine/result.h"

#include <glm/glm.hpp>

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vitrine::pipeline::reconstruct {

// The ArUco dictionaries OpenCV 4.6 predefines, by the names the CLI takes ("4X4_50", ..., "ARUCO_ORIGINAL").
const std::vector<std::string>& arucoDictionaryNames();
// OpenCV's cv::aruco::PREDEFINED_DICTIONARY_NAME value for a name; an error lists the valid names.
Result<int> arucoDictionary(const std::string& name);

// The default marker sheet (assets/markers/): its dictionary and its markers' printed side.
inline constexpr const char* kDefaultMarkerDictionary = "4X4_50";
inline constexpr double kDefaultMarkerSizeMm = 40.0;

struct MarkerSpec {
    std::string dictionary = kDefaultMarkerDictionary;
    double sizeMm = kDefaultMarkerSizeMm; // the printed black square's side; 0 = not known (a KnownDistance gives the scale)
};
// "aruco:DICT[:SIZE_MM]" (--markers). Errors name the flag and the problem.
Result<MarkerSpec> parseMarkerSpec(const std::string& text);

// A known distance between the centres of the markers with ids a and b (--scale A:B=MM).
struct KnownDistance {
    int a = -1, b = -1;
    double mm = 0;
};
Result<KnownDistance> parseKnownDistance(const std::string& text);

// One marker found in one photo: its id and its four corners in COLMAP's pixel coordinates (the top-left
// corner of the top-left pixel at (0, 0)), in the marker's own order (its top-left, top-right,
// bottom-right, bottom-left as printed), refined to sub-pixel accuracy.
struct DetectedMarker {
    int id = -1;
    std::array<glm::dvec2, 4> corners{};
    // The square through the middle of the black border, where it could be measured (borderFraction > 0):
    // side borderFraction x SIZE (5/6 for 4X4), free of the bias that blur and the tone curve give the
    // outer edges (marker_detect.cpp); the size scale uses it.
    double borderFraction = 0;
    std::array<glm::dvec2, 4> borderCorners{};
};
// Detects the markers of `dictionary` (arucoDictionary's value) in an image file. Errors: an unreadable image.
Result<std::vector<DetectedMarker>> detectArucoMarkers(const std::filesystem::path& image, int dictionary);

// A pinhole view: x_cam = R X + t, pixel = (fx x/z + cx, fy y/z + cy) in COLMAP's pixel coordinates.
struct PinholeView {
    double fx = 0, fy = 0, cx = 0, cy = 0;
    glm::dmat3 R{1.0};
    glm::dvec3 t{0.0};
    glm::dvec3 centre() const { return -glm::transpose(R) * t; }
};
struct PixelObservation {
    PinholeView view;
    glm::dvec2 xy{0.0};
};

struct TriangulationSettings {
    double maxReprojectionPx = 2.0;     // an observation farther than this from the point's projection is rejected
    int gaussNewtonIterations = 5;      // after the linear estimate
    double minTriangulationAngleDeg = 1.0; // the widest pair of rays used must open at least this much
};
struct TriangulatedPoint {
    glm::dvec3 X{0.0};
    size_t used = 0, rejected = 0; // observations kept, observations rejected as outliers
    double rmsPx = 0;              // reprojection error of the kept ones
};
// Linear triangulation (DLT, Hartley & Zisserman 2004 §12.2) refined by Gauss-Newton on the reprojection
// error (§12.4's cost, minimised iteratively), then the worst observation beyond maxReprojectionPx dropped
// and the point re-solved, until all remaining agree. Nothing when fewer than two observations remain,
// the point lies behind a camera, or the rays are too nearly parallel.
std::optional<TriangulatedPoint> triangulatePoint(const std::vector<PixelObservation>& observations, const TriangulationSettings& settings = {});

// A similarity x' = scale * rotation * x + translation.
struct Similarity {
    double scale = 1.0;
    glm::dmat3 rotation{1.0};
    glm::dvec3 translation{0.0};
    glm::dvec3 apply(const glm::dvec3& x) const { return scale * (rotation * x) + translation; }
};
// Moves a COLMAP model into another frame: points X' = s A X + b, cameras R' = R A^T, t' = s t - R' b
// (the projections are unchanged).
void transformModel(SparseModel& model, const Similarity& similarity);

struct MarkerSettings {
    MarkerSpec spec;
    std::optional<KnownDistance> distance; // when given, it sets the scale (the marker size is then only checked)
    TriangulationSettings triangulation;
    int minPhotosPerCorner = 2;
};

struct MarkerFigures {
    int id = -1;
    std::vector<std::string> photos;             // where it was detected
    std::array<std::optional<glm::dvec3>, 4> corners; // triangulated, in the structure from motion's frame
    std::array<std::optional<glm::dvec3>, 4> borderCorners; // the border's centre square (DetectedMarker), triangulated
    double borderFraction = 0;
};

struct MarkerResult {
    std::string dictionary;
    double sizeMm = 0;
    std::vector<MarkerFigures> markers;  // every id detected anywhere, ascending
    size_t photosSearched = 0, photosWithMarkers = 0, detections = 0;
    size_t cornersTriangulated = 0, cornersRejected = 0; // corners seen twice or more and not triangulated: rejected
    size_t observationsRejected = 0;     // single detections beyond maxReprojectionPx
    double cornerReprojectionRmsPx = 0;  // over the kept observations
    // Scale: mm per structure-from-motion unit.
    std::optional<double> sizeScale;     // median of SIZE / measured over the complete markers' edges
    size_t edges = 0, edgesFromBorder = 0; // edges used for the size scale; those from the border's centre square
    double edgeResidualRmsPercent = 0, edgeResidualMaxPercent = 0; // (scale x measured - SIZE) / SIZE, with the scale used
    std::optional<double> distanceScale; // from the KnownDistance
    double distanceMeasuredWithSizeScaleMm = 0; // the known distance as the size scale measures it (both given)
    std::string distanceProblem;         // why the KnownDistance could not be used (empty when it was or was not given)
    double scale = 0;                    // the one used
    std::string scaleSource;             // "marker size" or "--scale A:B=MM"
    // The plane and the frame.
    double planeRmsMm = 0;               // distance of the corners to their least-squares plane, after scaling
    glm::dvec3 upInModel{0.0};           // the plane's normal in the structure from motion's frame
    std::string originFrom;              // "object points", "camera axes" or "markers"
    size_t markersAlongX = 0;            // markers whose top and bottom edges gave +X
    Similarity toMarkerFrame;            // structure from motion -> marker frame (mm)
};

// Reads workspace/sparse (PINHOLE cameras) and workspace/images, detects, triangulates, scales and
// orients. Errors (the caller keeps the model unscaled): no marker of the dictionary in any photo ("no
// ArUco markers of dictionary 4X4_50 (40 mm) found in the 20 photos"), too few corners triangulated for
// a plane, no complete marker for the size and no usable distance; an unreadable workspace.
Result<MarkerResult> scaleFromMarkers(const std::filesystem::path& workspace, const MarkerSettings& settings, const ProgressFn& progress = {});

// The same from detections already made: `detections[i]` are the markers found in model.images[i], whose
// camera must be a pinhole one; `searched` how many photos were looked at (for the messages).
Result<MarkerResult> scaleFromDetections(const SparseModel& model, const std::vector<std::vector<DetectedMarker>>& detections, const MarkerSettings& settings,
                                         const std::string& cameraFile = "cameras.txt");

// report.json's "markers" object (docs/reconstruct.md lists the fields).
std::string markerReportJson(const MarkerResult& result);

} // namespace vitrine::pipeline::reconstruct
