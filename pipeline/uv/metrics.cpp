// Parameterisation distortion measures (uv_detail.h).
//   Stretch: Sander, Snyder, Gortler & Hoppe 2001, "Texture Mapping Progressive Meshes", §3: the
//   Jacobian [S_s S_t] of the uv -> surface map of each triangle, its singular values Gamma >= gamma,
//   L2(T) = sqrt((Gamma^2 + gamma^2) / 2), Linf(T) = Gamma; over the mesh L2 = sqrt(sum L2(T)^2 A(T) /
//   sum A(T)) with A the 3D area, both normalised by sqrt(sum A_uv / sum A) so that 1 is ideal.
//   Area distortion: r = (A_uv / sum A_uv) / (A / sum A), reported as max(r, 1/r).
//   Angle distortion: |uv corner angle - 3D corner angle|, degrees.
#include "uv_detail.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vitrine::pipeline::uv::detail {

TriangleStretch triangleStretch(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                                const glm::dvec2& q0, const glm::dvec2& q1, const glm::dvec2& q2) {
    TriangleStretch s;
    const double s0 = q0.x, t0 = q0.y, s1 = q1.x, t1 = q1.y, s2 = q2.x, t2 = q2.y;
    s.uvArea = 0.5 * ((s1 - s0) * (t2 - t0) - (s2 - s0) * (t1 - t0));
    if (s.uvArea == 0) {
        s.gammaMax = s.gammaMin = s.l2 = std::numeric_limits<double>::infinity();
        return s;
    }
    const glm::dvec3 Ss = (p0 * (t1 - t2) + p1 * (t2 - t0) + p2 * (t0 - t1)) / (2 * s.uvArea);
    const glm::dvec3 St = (p0 * (s2 - s1) + p1 * (s0 - s2) + p2 * (s1 - s0)) / (2 * s.uvArea);
    const double a = glm::dot(Ss, Ss), b = glm::dot(Ss, St), c = glm::dot(St, St);
    const double root = std::sqrt((a - c) * (a - c) + 4 * b * b);
    s.gammaMax = std::sqrt(std::max(0.0, (a + c + root) / 2));
    s.gammaMin = std::sqrt(std::max(0.0, (a + c - root) / 2));
    s.l2 = std::sqrt((a + c) / 2);
    return s;
}

namespace {
double angleAt(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 u = b - a, v = c - a;
    return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}
double angleAt(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    const glm::dvec2 u = b - a, v = c - a;
    return std::atan2(std::abs(u.x * v.y - u.y * v.x), glm::dot(u, v));
}
} // namespace

void measureDistortion(const TriMesh& mesh, const std::vector<Chart>& charts, AtlasReport& report) {
    double sum3d = 0, sumUv = 0;
    for (const auto& c : charts)
        for (size_t t = 0; t < c.local.size(); ++t) {
            const auto& L = c.local[t];
            const glm::dvec3 p0 = mesh.positions[c.vertices[L[0]]], p1 = mesh.positions[c.vertices[L[1]]], p2 = mesh.positions[c.vertices[L[2]]];
            const glm::dvec2 a = c.uv[L[1]] - c.uv[L[0]], b = c.uv[L[2]] - c.uv[L[0]];
            sum3d += 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
            sumUv += 0.5 * std::abs(a.x * b.y - a.y * b.x);
        }
    if (!(sum3d > 0 && sumUv > 0)) return;
    const double k = std::sqrt(sumUv / sum3d);
    double l2 = 0, linf = 0, areaMax = 1, areaMean = 0, angSum = 0, angMax = 0;
    size_t corners = 0;
    for (const auto& c : charts)
        for (size_t t = 0; t < c.local.size(); ++t) {
            const auto& L = c.local[t];
            const glm::dvec3 p[3] = {mesh.positions[c.vertices[L[0]]], mesh.positions[c.vertices[L[1]]], mesh.positions[c.vertices[L[2]]]};
            const glm::dvec2 q[3] = {c.uv[L[0]], c.uv[L[1]], c.uv[L[2]]};
            const double a3 = 0.5 * glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
            if (!(a3 > 0)) continue;
            const TriangleStretch s = triangleStretch(p[0], p[1], p[2], q[0], q[1], q[2]);
            l2 += s.l2 * s.l2 * a3;
            linf = std::max(linf, s.gammaMax);
            const double r = (std::abs(s.uvArea) / sumUv) / (a3 / sum3d);
            const double d = r > 0 ? std::max(r, 1 / r) : std::numeric_limits<double>::infinity();
            areaMax = std::max(areaMax, d), areaMean += d * a3;
            for (int j = 0; j < 3; ++j) {
                const double e = std::abs(angleAt(p[j], p[(j + 1) % 3], p[(j + 2) % 3]) - angleAt(q[j], q[(j + 1) % 3], q[(j + 2) % 3]));
                angSum += e, angMax = std::max(angMax, e), ++corners;
            }
        }
    report.stretchL2 = std::sqrt(l2 / sum3d) * k;
    report.stretchLinf = linf * k;
    report.areaDistortionMax = areaMax;
    report.areaDistortionMean = areaMean / sum3d;
    report.angleDistortionMeanDeg = corners ? angSum / corners * 180.0 / M_PI : 0;
    report.angleDistortionMaxDeg = angMax * 180.0 / M_PI;
}

} // namespace vitrine::pipeline::uv::detail
