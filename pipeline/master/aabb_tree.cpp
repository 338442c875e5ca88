#include "vitrine/pipeline/master/aabb_tree.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vitrine::pipeline::master {

ClosestPoint closestPointOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    // Ericson 2005 §5.1.5: classify p against the Voronoi regions of the vertices, edges and face.
    ClosestPoint r;
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    auto done = [&](double u, double v, double w) {
        r.bary = {u, v, w};
        r.point = u * a + v * b + w * c;
        const glm::dvec3 d = p - r.point;
        r.distance2 = glm::dot(d, d);
        return r;
    };
    if (d1 <= 0 && d2 <= 0) return done(1, 0, 0);
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return done(0, 1, 0);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        return done(1 - v, v, 0);
    }
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return done(0, 0, 1);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        return done(1 - w, 0, w);
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return done(0, 1 - w, w);
    }
    const double denom = va + vb + vc;
    if (!(std::abs(denom) > 0)) return done(1, 0, 0); // degenerate triangle: its first corner
    const double v = vb / denom, w = vc / denom;
    return done(1 - v - w, v, w);
}

AabbTree::AabbTree(const TriMesh& mesh) : m_mesh(mesh) {
    const size_t n = mesh.faces.size();
    m_order.resize(n);
    std::iota(m_order.begin(), m_order.end(), 0u);
    std::vector<glm::dvec3> centroids(n);
    for (size_t i = 0; i < n; ++i) {
        const auto& f = mesh.faces[i];
        centroids[i] = (mesh.positions[f[0]] + mesh.positions[f[1]] + mesh.positions[f[2]]) / 3.0;
    }
    m_nodes.reserve(n / 2 + 1);
    if (n) build(0, std::uint32_t(n), centroids);
}

std::uint32_t AabbTree::build(std::uint32_t first, std::uint32_t count, std::vector<glm::dvec3>& centroids) {
    const auto index = std::uint32_t(m_nodes.size());
    m_nodes.push_back({});
    glm::dvec3 mn(1e300), mx(-1e300), cmn(1e300), cmx(-1e300);
    for (std::uint32_t i = first; i < first + count; ++i) {
        const auto& f = m_mesh.faces[m_order[i]];
        for (auto v : f) mn = glm::min(mn, m_mesh.positions[v]), mx = glm::max(mx, m_mesh.positions[v]);
        cmn = glm::min(cmn, centroids[m_order[i]]), cmx = glm::max(cmx, centroids[m_order[i]]);
    }
    m_nodes[index].min = mn;
    m_nodes[index].max = mx;
    if (count <= 4) {
        m_nodes[index].first = first;
        m_nodes[index].count = count;
        return index;
    }
    const glm::dvec3 ext = cmx - cmn;
    const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
    const std::uint32_t half = count / 2;
    std::nth_element(m_order.begin() + first, m_order.begin() + first + half, m_order.begin() + first + count,
                     [&](std::uint32_t a, std::uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
    build(first, half, centroids); // left child is index + 1
    const std::uint32_t right = build(first + half, count - half, centroids);
    m_nodes[index].first = right;
    m_nodes[index].count = 0;
    return index;
}

static double boxDistance2(const glm::dvec3& p, const glm::dvec3& mn, const glm::dvec3& mx) {
    const glm::dvec3 d = glm::max(glm::max(mn - p, p - mx), glm::dvec3(0.0));
    return glm::dot(d, d);
}

ClosestPoint AabbTree::closest(const glm::dvec3& p, double maxDistance2) const {
    ClosestPoint best;
    best.distance2 = maxDistance2;
    if (m_nodes.empty()) { best.distance2 = 1e300; return best; }
    std::uint32_t stack[128];
    int sp = 0;
    stack[sp++] = 0;
    bool found = false;
    while (sp) {
        const Node& nd = m_nodes[stack[--sp]];
        if (boxDistance2(p, nd.min, nd.max) >= best.distance2) continue;
        if (nd.count) {
            for (std::uint32_t i = nd.first; i < nd.first + nd.count; ++i) {
                const auto& f = m_mesh.faces[m_order[i]];
                ClosestPoint c = closestPointOnTriangle(p, m_mesh.positions[f[0]], m_mesh.positions[f[1]], m_mesh.positions[f[2]]);
                if (c.distance2 < best.distance2) {
                    c.face = m_order[i];
                    best = c;
                    found = true;
                }
            }
            continue;
        }
        const std::uint32_t l = std::uint32_t(&nd - m_nodes.data()) + 1, r = nd.first;
        const double dl = boxDistance2(p, m_nodes[l].min, m_nodes[l].max), dr = boxDistance2(p, m_nodes[r].min, m_nodes[r].max);
        // Push the farther child first so the nearer one is searched first.
        if (dl < dr) { stack[sp++] = r; stack[sp++] = l; }
        else { stack[sp++] = l; stack[sp++] = r; }
    }
    if (!found) best.distance2 = 1e300;
    return best;
}

bool AabbTree::within(const glm::dvec3& p, double maxDistance2) const {
    // As closest(), but done at the first triangle closer than the radius: the enforcement's yes/no
    // test (remesh.cpp), where most points have one in the first leaf they visit.
    if (m_nodes.empty()) return false;
    std::uint32_t stack[128];
    int sp = 0;
    stack[sp++] = 0;
    while (sp) {
        const Node& nd = m_nodes[stack[--sp]];
        if (boxDistance2(p, nd.min, nd.max) > maxDistance2) continue;
        if (nd.count) {
            for (std::uint32_t i = nd.first; i < nd.first + nd.count; ++i) {
                const auto& f = m_mesh.faces[m_order[i]];
                if (closestPointOnTriangle(p, m_mesh.positions[f[0]], m_mesh.positions[f[1]], m_mesh.positions[f[2]]).distance2 <= maxDistance2)
                    return true;
            }
            continue;
        }
        const std::uint32_t l = std::uint32_t(&nd - m_nodes.data()) + 1, r = nd.first;
        const double dl = boxDistance2(p, m_nodes[l].min, m_nodes[l].max), dr = boxDistance2(p, m_nodes[r].min, m_nodes[r].max);
        if (dl < dr) { stack[sp++] = r; stack[sp++] = l; }
        else { stack[sp++] = l; stack[sp++] = r; }
    }
    return false;
}

glm::vec4 AabbTree::colorAt(const ClosestPoint& c) const {
    if (!m_mesh.hasColors()) return glm::vec4(1.0f);
    const auto& f = m_mesh.faces[c.face];
    return float(c.bary.x) * m_mesh.colors[f[0]] + float(c.bary.y) * m_mesh.colors[f[1]] + float(c.bary.z) * m_mesh.colors[f[2]];
}

DistanceStats distanceToSurface(const TriMesh& from, const AabbTree& to) {
    struct Acc { double max = 0, sum = 0, sum2 = 0; size_t n = 0; };
    const size_t nv = from.positions.size(), nf = from.faces.size();
    const Acc acc = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, nv + nf), Acc{},
        [&](const tbb::blocked_range<size_t>& r, Acc a) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                glm::dvec3 p;
                if (i < nv) p = from.positions[i];
                else {
                    const auto& f = from.faces[i - nv];
                    p = (from.positions[f[0]] + from.positions[f[1]] + from.positions[f[2]]) / 3.0;
                }
                const double d = std::sqrt(to.closest(p).distance2);
                a.max = std::max(a.max, d);
                a.sum += d;
                a.sum2 += d * d;
                ++a.n;
            }
            return a;
        },
        [](Acc a, const Acc& b) { a.max = std::max(a.max, b.max); a.sum += b.sum; a.sum2 += b.sum2; a.n += b.n; return a; });
    DistanceStats s;
    s.samples = acc.n;
    if (acc.n) { s.max = acc.max; s.mean = acc.sum / double(acc.n); s.rms = std::sqrt(acc.sum2 / double(acc.n)); }
    return s;
}

} // namespace vitrine::pipeline::master
