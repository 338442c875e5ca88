// Least squares conformal maps (Lévy, Petitjean, Ray & Maillot 2002, "Least Squares Conformal Maps for
// Automatic Texture Atlas Generation", §4): per triangle, in an orthonormal frame of its plane, the
// residual of the Cauchy-Riemann equations grad v = R90 grad u, weighted by the triangle's area; two
// pinned vertices (the chart's extremes along its principal direction) fix the similarity. The normal
// equations are solved with Eigen's SimplicialLDLT. A tiny uniform Dirichlet term (1e-9 of the mean
// diagonal) keeps vertices that only zero-area faces touch determined; it does not change the map
// measurably. The result is scaled so that its uv area equals the chart's 3D area (mm).
#include "uv_detail.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::uv::detail {

FlattenStats chartStats(const MeshInfo& info, const Chart& chart) {
    FlattenStats stats;
    double l2sum = 0, asum = 0;
    for (size_t t = 0; t < chart.local.size(); ++t) {
        const double area = info.area[chart.faces[t]];
        if (!(area > 0)) continue;
        const auto& L = chart.local[t];
        const auto& P = info.mesh->positions;
        const TriangleStretch s = triangleStretch(P[chart.vertices[L[0]]], P[chart.vertices[L[1]]], P[chart.vertices[L[2]]], chart.uv[L[0]],
                                                  chart.uv[L[1]], chart.uv[L[2]]);
        // A flip, or a triangle collapsed to (numerically) nothing in uv.
        if (!(s.uvArea > 1e-12 * area)) {
            ++stats.flipped;
            continue;
        }
        l2sum += s.l2 * s.l2 * area, asum += area;
    }
    // Normalised by the chart's uv / 3D area ratio (Sander et al. 2001), so that 1 is ideal.
    double uvArea = 0;
    for (const auto& L : chart.local) {
        const glm::dvec2 a = chart.uv[L[1]] - chart.uv[L[0]], b = chart.uv[L[2]] - chart.uv[L[0]];
        uvArea += 0.5 * std::abs(a.x * b.y - a.y * b.x);
    }
    const double k = chart.area3d > 0 && uvArea > 0 ? std::sqrt(uvArea / chart.area3d) : 1.0;
    stats.stretchL2 = asum > 0 ? std::sqrt(l2sum / asum) * k : 1.0;
    return stats;
}

bool flattenLscm(const MeshInfo& info, Chart& chart, FlattenStats& stats) {
    const auto& mesh = *info.mesh;
    const size_t n = chart.vertices.size();
    auto P = [&](std::uint32_t l) { return mesh.positions[chart.vertices[l]]; };
    // Pins: extremes along the principal axis of the chart's vertices.
    glm::dvec3 mean(0);
    for (size_t i = 0; i < n; ++i) mean += P(std::uint32_t(i));
    mean /= double(n);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < n; ++i) {
        const glm::dvec3 d = P(std::uint32_t(i)) - mean;
        const Eigen::Vector3d e(d.x, d.y, d.z);
        cov += e * e.transpose();
    }
    const Eigen::Vector3d ax = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
    std::uint32_t pin0 = 0, pin1 = 0;
    double lo = 1e300, hi = -1e300;
    for (size_t i = 0; i < n; ++i) {
        const glm::dvec3 d = P(std::uint32_t(i)) - mean;
        const double t = d.x * ax.x() + d.y * ax.y() + d.z * ax.z();
        if (t < lo) lo = t, pin0 = std::uint32_t(i);
        if (t > hi) hi = t, pin1 = std::uint32_t(i);
    }
    if (pin0 == pin1) pin1 = (pin0 + 1) % std::uint32_t(n);
    const double span = std::max(glm::length(P(pin1) - P(pin0)), 1e-9);
    // Unknown index of local vertex i: 2*col(i) (u) and 2*col(i)+1 (v); pins have col -1.
    std::vector<int> col(n, -1);
    int free = 0;
    for (size_t i = 0; i < n; ++i)
        if (i != pin0 && i != pin1) col[i] = free++;
    const glm::dvec2 pinUv[2] = {{0, 0}, {span, 0}};
    auto pinned = [&](std::uint32_t l) -> const glm::dvec2* { return l == pin0 ? &pinUv[0] : l == pin1 ? &pinUv[1] : nullptr; };

    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(chart.local.size() * 72);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * free);
    double diagSum = 0;
    for (size_t t = 0; t < chart.local.size(); ++t) {
        const double area = info.area[chart.faces[t]];
        if (!(area > 0)) continue;
        const auto& L = chart.local[t];
        const glm::dvec3 p0 = P(L[0]), p1 = P(L[1]), p2 = P(L[2]);
        const glm::dvec3 e1 = glm::normalize(p1 - p0), nrm = info.normal[chart.faces[t]], e2 = glm::cross(nrm, e1);
        const glm::dvec2 x[3] = {{0, 0}, {glm::length(p1 - p0), 0}, {glm::dot(p2 - p0, e1), glm::dot(p2 - p0, e2)}};
        // Gradient of barycentric j: R90(x[j+2] - x[j+1]) / (2A); residual r = sum_j v_j g_j - u_j R90 g_j.
        double cu[2][3], cv[2][3];
        for (int j = 0; j < 3; ++j) {
            const glm::dvec2 e = x[(j + 2) % 3] - x[(j + 1) % 3];
            const glm::dvec2 g = glm::dvec2(-e.y, e.x) / (2 * area);
            const glm::dvec2 rg(-g.y, g.x);
            cv[0][j] = g.x, cv[1][j] = g.y, cu[0][j] = -rg.x, cu[1][j] = -rg.y;
        }
        for (int r = 0; r < 2; ++r) {
            // Row entries: (unknown or pin, coefficient), 6 of them.
            int idx[6];
            double c[6];
            const glm::dvec2* pins[6];
            for (int j = 0; j < 3; ++j) {
                const std::uint32_t l = L[j];
                pins[2 * j] = pins[2 * j + 1] = pinned(l);
                idx[2 * j] = col[l] < 0 ? -1 : 2 * col[l], idx[2 * j + 1] = col[l] < 0 ? -1 : 2 * col[l] + 1;
                c[2 * j] = cu[r][j], c[2 * j + 1] = cv[r][j];
            }
            double fixed = 0; // contribution of pinned unknowns to the residual
            for (int a = 0; a < 6; ++a)
                if (idx[a] < 0) fixed += c[a] * (a % 2 == 0 ? pins[a]->x : pins[a]->y);
            for (int a = 0; a < 6; ++a) {
                if (idx[a] < 0) continue;
                rhs[idx[a]] -= area * c[a] * fixed;
                for (int b = 0; b < 6; ++b)
                    if (idx[b] >= 0) trip.emplace_back(idx[a], idx[b], area * c[a] * c[b]);
                diagSum += area * c[a] * c[a];
            }
        }
    }
    if (free > 0) {
        const double eps = 1e-9 * std::max(diagSum / (2 * free), 1e-30);
        for (const auto& L : chart.local)
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t a = L[k], b = L[(k + 1) % 3];
                for (int d = 0; d < 2; ++d) {
                    const int ia = col[a] < 0 ? -1 : 2 * col[a] + d, ib = col[b] < 0 ? -1 : 2 * col[b] + d;
                    const double pa = pinned(a) ? (*pinned(a))[d] : 0, pb = pinned(b) ? (*pinned(b))[d] : 0;
                    if (ia >= 0) trip.emplace_back(ia, ia, eps);
                    if (ib >= 0) trip.emplace_back(ib, ib, eps);
                    if (ia >= 0 && ib >= 0) trip.emplace_back(ia, ib, -eps), trip.emplace_back(ib, ia, -eps);
                    if (ia >= 0 && ib < 0) rhs[ia] += eps * pb;
                    if (ib >= 0 && ia < 0) rhs[ib] += eps * pa;
                }
            }
        Eigen::SparseMatrix<double> A(2 * free, 2 * free);
        A.setFromTriplets(trip.begin(), trip.end());
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
        if (solver.info() != Eigen::Success) return false;
        const Eigen::VectorXd x = solver.solve(rhs);
        if (solver.info() != Eigen::Success || !x.allFinite()) return false;
        for (size_t i = 0; i < n; ++i)
            if (col[i] >= 0) chart.uv[i] = {x[2 * col[i]], x[2 * col[i] + 1]};
    }
    chart.uv[pin0] = pinUv[0], chart.uv[pin1] = pinUv[1];

    // Orientation: the conformal residual prefers orientation-preserving maps; mirror if most of the
    // area came out negative (possible for a chart folded over itself).
    double signedArea = 0;
    for (const auto& L : chart.local) {
        const glm::dvec2 a = chart.uv[L[1]] - chart.uv[L[0]], b = chart.uv[L[2]] - chart.uv[L[0]];
        signedArea += 0.5 * (a.x * b.y - a.y * b.x);
    }
    if (signedArea < 0)
        for (auto& q : chart.uv) q.y = -q.y;
    const double k = std::abs(signedArea) > 0 ? std::sqrt(chart.area3d / std::abs(signedArea)) : 1.0;
    for (auto& q : chart.uv) q *= k;

    stats = chartStats(info, chart);
    return true;
}

} // namespace vitrine::pipeline::uv::detail
