// Triangulation of marker corners and the similarity into the marker frame (markers.h). References:
// Hartley & Zisserman 2004, "Multiple View Geometry in Computer Vision", 2nd ed., §12.2 (the linear
// triangulation method) and §12.4-12.5 (the reprojection-error cost it refines).
#include "vitrine/pipeline/reconstruct/markers.h"

#include <Eigen/Dense>

#include <cmath>
#include <numbers>

namespace vitrine::pipeline::reconstruct {
namespace {

Eigen::Matrix3d toEigen(const glm::dmat3& m) {
    Eigen::Matrix3d e;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) e(r, c) = m[c][r]; // glm is column-major: m[column][row]
    return e;
}
Eigen::Vector3d toEigen(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

// The point's projection error (px) in one view; +inf behind the camera.
double reprojection(const PixelObservation& o, const Eigen::Vector3d& X) {
    const Eigen::Vector3d p = toEigen(o.view.R) * X + toEigen(o.view.t);
    if (!(p.z() > 0)) return INFINITY;
    return std::hypot(o.view.fx * p.x() / p.z() + o.view.cx - o.xy.x, o.view.fy * p.y() / p.z() + o.view.cy - o.xy.y);
}

// DLT on normalised image coordinates (each row of A scaled alike, which is the normalisation H&Z §12.2
// and §4.4 ask for), then Gauss-Newton on the pixel reprojection error.
std::optional<Eigen::Vector3d> solve(const std::vector<const PixelObservation*>& obs, int iterations) {
    Eigen::MatrixXd A(2 * obs.size(), 4);
    for (size_t i = 0; i < obs.size(); ++i) {
        const PinholeView& v = obs[i]->view;
        Eigen::Matrix<double, 3, 4> P;
        P.block<3, 3>(0, 0) = toEigen(v.R);
        P.col(3) = toEigen(v.t);
        const double x = (obs[i]->xy.x - v.cx) / v.fx, y = (obs[i]->xy.y - v.cy) / v.fy;
        A.row(Eigen::Index(2 * i)) = x * P.row(2) - P.row(0);
        A.row(Eigen::Index(2 * i + 1)) = y * P.row(2) - P.row(1);
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::Vector4d h = svd.matrixV().col(3);
    if (std::abs(h(3)) < 1e-12 * h.head<3>().norm()) return std::nullopt; // a point at infinity
    Eigen::Vector3d X = h.head<3>() / h(3);
    for (int it = 0; it < iterations; ++it) {
        Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
        Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
        for (const PixelObservation* o : obs) {
            const Eigen::Matrix3d R = toEigen(o->view.R);
            const Eigen::Vector3d p = R * X + toEigen(o->view.t);
            if (!(p.z() > 0)) return std::nullopt;
            Eigen::Matrix<double, 2, 3> J;
            J.row(0) = o->view.fx * (R.row(0) / p.z() - p.x() / (p.z() * p.z()) * R.row(2));
            J.row(1) = o->view.fy * (R.row(1) / p.z() - p.y() / (p.z() * p.z()) * R.row(2));
            const Eigen::Vector2d r(o->view.fx * p.x() / p.z() + o->view.cx - o->xy.x, o->view.fy * p.y() / p.z() + o->view.cy - o->xy.y);
            JtJ += J.transpose() * J;
            Jtr += J.transpose() * r;
        }
        const Eigen::Vector3d dx = JtJ.ldlt().solve(-Jtr);
        if (!dx.allFinite()) return std::nullopt;
        X += dx;
        if (dx.norm() < 1e-12 * (1 + X.norm())) break;
    }
    return X;
}

} // namespace

std::optional<TriangulatedPoint> triangulatePoint(const std::vector<PixelObservation>& observations, const TriangulationSettings& s) {
    std::vector<const PixelObservation*> obs;
    for (const auto& o : observations) obs.push_back(&o);
    size_t rejected = 0;
    while (obs.size() >= 2) {
        auto X = solve(obs, s.gaussNewtonIterations);
        if (!X) return std::nullopt;
        size_t worst = 0;
        double worstErr = -1, sum2 = 0;
        for (size_t i = 0; i < obs.size(); ++i) {
            const double e = reprojection(*obs[i], *X);
            sum2 += e * e;
            if (e > worstErr) worstErr = e, worst = i;
        }
        if (worstErr > s.maxReprojectionPx) {
            obs.erase(obs.begin() + std::ptrdiff_t(worst));
            ++rejected;
            continue;
        }
        // The widest angle between two of the rays that meet at X.
        double maxAngle = 0;
        for (size_t i = 0; i < obs.size(); ++i)
            for (size_t j = i + 1; j < obs.size(); ++j) {
                const Eigen::Vector3d a = (toEigen(obs[i]->view.centre()) - *X).normalized(), b = (toEigen(obs[j]->view.centre()) - *X).normalized();
                maxAngle = std::max(maxAngle, std::acos(std::clamp(a.dot(b), -1.0, 1.0)));
            }
        if (maxAngle * 180.0 / std::numbers::pi < s.minTriangulationAngleDeg) return std::nullopt;
        TriangulatedPoint p;
        p.X = glm::dvec3(X->x(), X->y(), X->z());
        p.used = obs.size();
        p.rejected = rejected;
        p.rmsPx = std::sqrt(sum2 / double(obs.size()));
        return p;
    }
    return std::nullopt;
}

void transformModel(SparseModel& model, const Similarity& S) {
    for (auto& p : model.points) p.xyz = S.apply(p.xyz);
    for (auto& im : model.images) {
        // x_cam = R X + t with X = A^T (X' - b) / s; scaling camera coordinates by s keeps every projection:
        // s x_cam = R A^T X' + (s t - R A^T b).
        const glm::dmat3 R2 = im.R * glm::transpose(S.rotation);
        im.t = S.scale * im.t - R2 * S.translation;
        im.R = R2;
        im.q = quaternionFromRotation(R2);
        im.R = rotationFromQuaternion(im.q); // what the file will hold
    }
}

} // namespace vitrine::pipeline::reconstruct
