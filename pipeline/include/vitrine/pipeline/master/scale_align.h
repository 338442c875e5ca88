#pragma once
// Scale and alignment: the master model leaves this step in millimetres, in the reference frame
// when one is given. Three sources, applied in this order:
//   1. marker pairs with known distances (e.g. the four crosses of a ColorChecker Passport): the
//      uniform scale is the mean of known / measured over the pairs (applied about the origin);
//   2. coded targets: reference positions (mm) and the matching points measured on the mesh, paired
//      by id, solved as a similarity (Umeyama 1991, "Least-squares estimation of transformation
//      parameters between two point patterns"), with the residual of every target;
//   3. point-to-plane ICP against a reference mesh (Chen & Medioni 1992; the linearisation of
//      Low 2004, "Linear least-squares optimization for point-to-plane ICP"), rigid.
#include "vitrine/pipeline/master/tri_mesh.h"

#include <filesystem>
#include <optional>
#include <string>

namespace vitrine::pipeline::master {

struct MarkerPair {
    glm::dvec3 a{0.0}, b{0.0};             // points on the scan (mm as read), used when the ids are absent
    std::optional<std::uint32_t> vertexA, vertexB; // or vertex ids of the input mesh
    double knownMm = 0;                    // the true distance
};

struct TargetPoint {
    std::string id;
    glm::dvec3 p{0.0};
};
// "id x y z" per line; '#' starts a comment. Errors name the file and line (NaN, missing fields,
// duplicate ids).
Result<std::vector<TargetPoint>> readTargets(const std::filesystem::path& path);

struct Similarity {
    double scale = 1.0;
    glm::dmat3 rotation{1.0};
    glm::dvec3 translation{0.0};
    glm::dvec3 apply(const glm::dvec3& p) const { return scale * (rotation * p) + translation; }
};
// Least-squares similarity (or rigid when withScale is false) mapping src[i] to dst[i]. Needs 3
// non-collinear pairs.
Result<Similarity> umeyama(const std::vector<glm::dvec3>& src, const std::vector<glm::dvec3>& dst, bool withScale = true);

struct IcpSettings {
    int iterations = 40;
    size_t samples = 20000;        // moving-mesh vertices used per iteration
    double maxPairDistance = 0;    // mm; 0: 5 % of the reference's bbox diagonal
    double convergence = 1e-7;     // stop when the update moves points by less than this x D
};
struct IcpReport {
    int iterations = 0;
    size_t pairs = 0;
    double rmsBefore = 0, rmsAfter = 0; // point-to-plane, mm
};
Result<Similarity> icpPointToPlane(const TriMesh& moving, const TriMesh& reference, const IcpSettings& settings = {},
                                   IcpReport* report = nullptr);

struct ScaleSettings {
    std::vector<MarkerPair> markers;
    std::vector<TargetPoint> targets;     // reference positions, mm
    std::vector<TargetPoint> meshTargets; // the same ids measured on the scan
    const TriMesh* reference = nullptr;   // ICP reference (mm); not owned
    IcpSettings icp;
};

struct MarkerResidual { double measuredMm = 0, knownMm = 0, residualMm = 0; };
struct TargetResidual { std::string id; double residualMm = 0; };
struct ScaleReport {
    double markerScale = 1.0;
    std::vector<MarkerResidual> markers;  // after scaling
    bool targetsUsed = false;
    Similarity targetTransform;
    std::vector<TargetResidual> targets;
    double targetRms = 0;
    bool icpUsed = false;
    IcpReport icp;
    Similarity total;                      // the whole transform applied to the mesh
};

// Applies the transforms to `mesh` in place. Errors on bad markers (zero or non-finite distances,
// vertex ids out of range), fewer than 3 matched targets, or an ICP that finds no pairs.
Result<ScaleReport> scaleAndAlign(TriMesh& mesh, const ScaleSettings& settings);

} // namespace vitrine::pipeline::master
