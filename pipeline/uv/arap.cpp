// As-rigid-as-possible refinement of a chart's map (Liu, Zhang, Xu, Gotsman & Gortler 2008, "A Local/
// Global Approach to Mesh Parameterization", §3-4), started from LSCM:
//   local step: per triangle, the rotation R_t nearest (SVD, reflection removed) to the cross-covariance
//   S_t = sum_i cot(theta_i) (u_i - u_i+1)(x_i - x_i+1)^T of its uv and flat 3D edges (x in the
//   triangle's own orthonormal frame, theta_i the angle opposite edge i);
//   global step: the cotangent Laplacian system sum_j w_ij (u_i - u_j) = sum_t w_ij R_t (x_i - x_j),
//   factored once (SimplicialLDLT), one vertex pinned (rotations fix everything else).
// Triangles without area carry no weight; the same tiny uniform term as in lscm.cpp keeps their
// vertices determined. The result is rescaled so that its uv area equals the 3D area.
#include "uv_detail.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::uv::detail {

bool refineArap(const MeshInfo& info, Chart& chart, int iterations, FlattenStats& stats) {
    if (iterations <= 0 || chart.local.size() < 2) return false;
    const auto& P = info.mesh->positions;
    const size_t n = chart.vertices.size(), nt = chart.local.size();
    // Flat triangles and their cotangent weights: w[t][i] for edge (i, i+1), opposite corner i+2.
    std::vector<std::array<glm::dvec2, 3>> x(nt);
    std::vector<std::array<double, 3>> w(nt, {0, 0, 0});
    for (size_t t = 0; t < nt; ++t) {
        const auto& L = chart.local[t];
        const glm::dvec3 p0 = P[chart.vertices[L[0]]], p1 = P[chart.vertices[L[1]]], p2 = P[chart.vertices[L[2]]];
        if (!(info.area[chart.faces[t]] > 0)) continue;
        const glm::dvec3 e1 = glm::normalize(p1 - p0), e2 = glm::cross(info.normal[chart.faces[t]], e1);
        x[t] = {glm::dvec2(0), glm::dvec2(glm::length(p1 - p0), 0), glm::dvec2(glm::dot(p2 - p0, e1), glm::dot(p2 - p0, e2))};
        for (int i = 0; i < 3; ++i) {
            const glm::dvec2 a = x[t][i] - x[t][(i + 2) % 3], b = x[t][(i + 1) % 3] - x[t][(i + 2) % 3];
            const double cross = a.x * b.y - a.y * b.x;
            w[t][i] = std::clamp(glm::dot(a, b) / std::max(std::abs(cross), 1e-300), -1e4, 1e4) / 2;
        }
    }
    const std::uint32_t pin = 0;
    auto col = [&](std::uint32_t v) { return int(v) - 1; }; // vertex 0 pinned
    std::vector<Eigen::Triplet<double>> trip;
    double diag = 0;
    for (size_t t = 0; t < nt; ++t)
        for (int i = 0; i < 3; ++i) {
            const std::uint32_t a = chart.local[t][i], b = chart.local[t][(i + 1) % 3];
            const double wij = w[t][i];
            for (auto [p, q] : {std::pair{a, b}, std::pair{b, a}}) {
                if (p == pin) continue;
                trip.emplace_back(col(p), col(p), wij);
                if (q != pin) trip.emplace_back(col(p), col(q), -wij);
            }
            diag += std::abs(wij);
        }
    const double eps = 1e-9 * std::max(diag / double(n), 1e-30);
    for (const auto& L : chart.local)
        for (int k = 0; k < 3; ++k)
            for (auto [p, q] : {std::pair{L[k], L[(k + 1) % 3]}, std::pair{L[(k + 1) % 3], L[k]}}) {
                if (p == pin) continue;
                trip.emplace_back(col(p), col(p), eps);
                if (q != pin) trip.emplace_back(col(p), col(q), -eps);
            }
    Eigen::SparseMatrix<double> A(int(n) - 1, int(n) - 1);
    A.setFromTriplets(trip.begin(), trip.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
    if (solver.info() != Eigen::Success) return false;

    const std::vector<glm::dvec2> before = chart.uv;
    const double l2Before = stats.stretchL2;
    std::vector<Eigen::Matrix2d> R(nt, Eigen::Matrix2d::Identity());
    for (int it = 0; it < iterations; ++it) {
        for (size_t t = 0; t < nt; ++t) {
            Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
            for (int i = 0; i < 3; ++i) {
                const auto a = chart.local[t][i], b = chart.local[t][(i + 1) % 3];
                const glm::dvec2 du = chart.uv[a] - chart.uv[b], dx = x[t][i] - x[t][(i + 1) % 3];
                S += w[t][i] * Eigen::Vector2d(du.x, du.y) * Eigen::Vector2d(dx.x, dx.y).transpose();
            }
            Eigen::JacobiSVD<Eigen::Matrix2d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
            Eigen::Matrix2d U = svd.matrixU();
            if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(1) *= -1;
            R[t] = U * svd.matrixV().transpose();
        }
        Eigen::VectorXd bu = Eigen::VectorXd::Zero(int(n) - 1), bv = Eigen::VectorXd::Zero(int(n) - 1);
        const glm::dvec2 pinUv = chart.uv[pin];
        for (size_t t = 0; t < nt; ++t)
            for (int i = 0; i < 3; ++i) {
                const std::uint32_t a = chart.local[t][i], b = chart.local[t][(i + 1) % 3];
                const glm::dvec2 dx = x[t][i] - x[t][(i + 1) % 3];
                const Eigen::Vector2d r = w[t][i] * (R[t] * Eigen::Vector2d(dx.x, dx.y));
                if (a != pin) bu[col(a)] += r.x(), bv[col(a)] += r.y();
                if (b != pin) bu[col(b)] -= r.x(), bv[col(b)] -= r.y();
                // Pinned neighbours move to the right-hand side.
                if (a != pin && b == pin) bu[col(a)] += w[t][i] * pinUv.x, bv[col(a)] += w[t][i] * pinUv.y;
                if (b != pin && a == pin) bu[col(b)] += w[t][i] * pinUv.x, bv[col(b)] += w[t][i] * pinUv.y;
            }
        for (const auto& L : chart.local)
            for (int k = 0; k < 3; ++k)
                for (auto [p, q] : {std::pair{L[k], L[(k + 1) % 3]}, std::pair{L[(k + 1) % 3], L[k]}})
                    if (p != pin && q == pin) bu[col(p)] += eps * pinUv.x, bv[col(p)] += eps * pinUv.y;
        const Eigen::VectorXd u = solver.solve(bu), v = solver.solve(bv);
        if (!u.allFinite() || !v.allFinite()) {
            chart.uv = before;
            return false;
        }
        for (size_t i = 1; i < n; ++i) chart.uv[i] = {u[col(std::uint32_t(i))], v[col(std::uint32_t(i))]};
    }
    double uvArea = 0;
    for (const auto& L : chart.local) {
        const glm::dvec2 a = chart.uv[L[1]] - chart.uv[L[0]], b = chart.uv[L[2]] - chart.uv[L[0]];
        uvArea += 0.5 * (a.x * b.y - a.y * b.x);
    }
    if (uvArea > 0) {
        const double k = std::sqrt(chart.area3d / uvArea);
        for (auto& q : chart.uv) q *= k;
    }
    const FlattenStats after = chartStats(info, chart);
    if (!(uvArea > 0) || after.flipped > 0 || after.stretchL2 > l2Before) {
        chart.uv = before;
        return false;
    }
    stats = after;
    return true;
}

} // namespace vitrine::pipeline::uv::detail
