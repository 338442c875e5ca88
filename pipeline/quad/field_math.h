#pragma once
// Per-pair compatibility of the 4-RoSy orientation and 4-PoSy position fields (private to
// pipeline/quad). Instant Field-Aligned Meshes (Jakob et al. 2015, "IM15"): §3.1 (extrinsic
// orientation compatibility, eq. 3), §3.2 (extrinsic position compatibility, eq. 6-8). Written from
// the paper's equations. All vectors in mm / unit length; q is a unit tangent at a vertex of normal n,
// the lattice there is o + h (i q + j (n x q)), i, j integers.
#include <glm/glm.hpp>

#include <cmath>
#include <utility>

namespace vitrine::pipeline::quad::detail {

// floor and round by integer conversion: inlined (std::round is a libm call, 12 % of the benchmark's
// profile) and branch-free (the comparison as a 0/1 number: a branch on the sign of a lattice
// coordinate is mispredicted half the time). Lattice coordinates are far inside a 64-bit integer.
inline double fastFloor(double x) {
    const double i = double(static_cast<long long>(x));
    return i - double(i > x);
}
inline double fastRound(double x) { return fastFloor(x + 0.5); }

// The representatives of two 4-RoSy directions that agree best (IM15 eq. 3, extrinsic): among
// {±q0, ±n0×q0} and {±q1, ±n1×q1} the pair with the largest dot product.
inline std::pair<glm::dvec3, glm::dvec3> compatOrientation(const glm::dvec3& q0, const glm::dvec3& n0, const glm::dvec3& q1,
                                                           const glm::dvec3& n1) {
    const glm::dvec3 a[2] = {q0, glm::cross(n0, q0)};
    const glm::dvec3 b[2] = {q1, glm::cross(n1, q1)};
    double best = -1;
    int bi = 0, bj = 0;
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
            const double d = std::abs(glm::dot(a[i], b[j]));
            if (d > best) best = d, bi = i, bj = j;
        }
    const double s = glm::dot(a[bi], b[bj]) < 0 ? -1.0 : 1.0;
    return {a[bi], s * b[bj]};
}

// The rotation k (q1 turned k quarter turns about n1: q1, n1×q1, -q1, -n1×q1) that best matches q0.
inline glm::dvec3 matchedDirection(const glm::dvec3& q0, const glm::dvec3& q1, const glm::dvec3& n1) {
    const glm::dvec3 t1 = glm::cross(n1, q1);
    const double d[4] = {glm::dot(q0, q1), glm::dot(q0, t1), -glm::dot(q0, q1), -glm::dot(q0, t1)};
    int k = 0;
    for (int i = 1; i < 4; ++i)
        if (d[i] > d[k]) k = i;
    return k == 0 ? q1 : k == 1 ? t1 : k == 2 ? -q1 : -t1;
}

// The point closest to the midpoint of p0, p1 on the intersection line of the two tangent planes
// (Lagrange multipliers: x = m + a n0 + b n1 with n0.(x - p0) = 0 and n1.(x - p1) = 0). Nearly
// parallel planes are regularised (the 1e-4 in the determinant), which gives a point near the middle.
inline glm::dvec3 middlePoint(const glm::dvec3& p0, const glm::dvec3& n0, const glm::dvec3& p1, const glm::dvec3& n1) {
    const glm::dvec3 m = 0.5 * (p0 + p1);
    const double c = glm::dot(n0, n1);
    const double r0 = glm::dot(n0, p0 - m), r1 = glm::dot(n1, p1 - m);
    const double det = 1.0 - c * c + 1e-4;
    const double a = (r0 - c * r1) / det, b = (r1 - c * r0) / det;
    return m + a * n0 + b * n1;
}

// The lattice point of (o, q, t, h) at the lower corner of the cell containing x's projection.
inline glm::dvec3 latticeFloor(const glm::dvec3& o, const glm::dvec3& q, const glm::dvec3& t, double h, const glm::dvec3& x) {
    const glm::dvec3 d = x - o;
    return o + q * (fastFloor(glm::dot(d, q) / h) * h) + t * (fastFloor(glm::dot(d, t) / h) * h);
}

// The lattice point of (o, q, t, h) nearest x's projection (IM15 eq. 8, "round").
inline glm::dvec3 latticeRound(const glm::dvec3& o, const glm::dvec3& q, const glm::dvec3& t, double h, const glm::dvec3& x) {
    const glm::dvec3 d = x - o;
    return o + q * (fastRound(glm::dot(d, q) / h) * h) + t * (fastRound(glm::dot(d, t) / h) * h);
}

// The pair of lattice points, one of each vertex's lattice, that lie closest together near the two
// vertices' common middle point (IM15 eq. 6-7, extrinsic).
inline std::pair<glm::dvec3, glm::dvec3> compatPosition(const glm::dvec3& p0, const glm::dvec3& n0, const glm::dvec3& q0,
                                                        const glm::dvec3& o0, const glm::dvec3& p1, const glm::dvec3& n1,
                                                        const glm::dvec3& q1, const glm::dvec3& o1, double h) {
    const glm::dvec3 t0 = glm::cross(n0, q0), t1 = glm::cross(n1, q1);
    const glm::dvec3 mid = middlePoint(p0, n0, p1, n1);
    // The 4 corners of lattice 0's cell around the middle point, each with the point of lattice 1
    // nearest to it (the 4 x 4 comparison of the corners, done by rounding).
    const glm::dvec3 b0 = latticeFloor(o0, q0, t0, h, mid);
    double best = 1e300;
    glm::dvec3 r0(0.0), r1(0.0);
    for (int i = 0; i < 4; ++i) {
        const glm::dvec3 c0 = b0 + (q0 * double(i & 1) + t0 * double(i >> 1)) * h;
        const glm::dvec3 c1 = latticeRound(o1, q1, t1, h, c0);
        const glm::dvec3 d = c0 - c1;
        const double d2 = glm::dot(d, d);
        if (d2 < best) best = d2, r0 = c0, r1 = c1;
    }
    return {r0, r1};
}

} // namespace vitrine::pipeline::quad::detail
