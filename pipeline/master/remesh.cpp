// Botsch & Kobbelt 2004 isotropic remeshing with a measured distance bound (see remesh.h).
#include "vitrine/pipeline/master/remesh.h"

#include "halfedge_mesh.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/checked.h"
#include "vitrine/pipeline/master/surface_sample.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iterator>
#include <unordered_set>

namespace vitrine::pipeline::master {
namespace {

using detail::HalfedgeMesh;

glm::dvec3 faceNormalRaw(const HalfedgeMesh& m, int f) {
    const int h = m.faceHalfedge(f);
    const glm::dvec3 &a = m.pos[m.from(h)], &b = m.pos[m.to(h)], &c = m.pos[m.to(m.next(h))];
    return glm::cross(b - a, c - a);
}

// Per-vertex curvature of the input: the largest normal curvature along its edges,
// kappa_ij = 2 |n_i . (p_j - p_i)| / |p_j - p_i|^2 (the osculating circle through p_j tangent at p_i),
// smoothed twice over the one-ring to tame scan noise.
std::vector<double> inputCurvature(const TriMesh& in) {
    const size_t n = in.positions.size();
    std::vector<glm::dvec3> normal(n, glm::dvec3(0.0));
    for (const auto& f : in.faces) {
        const glm::dvec3 fn = glm::cross(in.positions[f[1]] - in.positions[f[0]], in.positions[f[2]] - in.positions[f[0]]);
        for (auto v : f) normal[v] += fn;
    }
    for (auto& v : normal) { const double l = glm::length(v); v = l > 0 ? v / l : glm::dvec3(0, 0, 1); }
    std::vector<double> k(n, 0.0);
    for (const auto& f : in.faces)
        for (int e = 0; e < 3; ++e) {
            const auto i = f[e], j = f[(e + 1) % 3];
            const glm::dvec3 d = in.positions[j] - in.positions[i];
            const double l2 = glm::dot(d, d);
            if (l2 <= 0) continue;
            k[i] = std::max(k[i], 2 * std::abs(glm::dot(normal[i], d)) / l2);
            k[j] = std::max(k[j], 2 * std::abs(glm::dot(normal[j], d)) / l2);
        }
    for (int pass = 0; pass < 2; ++pass) {
        std::vector<double> sum(n, 0.0), cnt(n, 0.0);
        for (const auto& f : in.faces)
            for (int e = 0; e < 3; ++e) {
                const auto i = f[e], j = f[(e + 1) % 3];
                sum[i] += k[j]; cnt[i] += 1;
                sum[j] += k[i]; cnt[j] += 1;
            }
        for (size_t i = 0; i < n; ++i) k[i] = 0.5 * k[i] + 0.5 * (cnt[i] > 0 ? sum[i] / cnt[i] : k[i]);
    }
    return k;
}

// The cells of a uniform grid that the boxes of the last enforcement round touch, each box grown by
// `grow` (enforceBound: only faces there are tested again).
class ChangedCells {
public:
    ChangedCells(double cell, double grow) : m_cell(cell), m_grow(grow) {}
    void assign(const std::vector<Box>& boxes) {
        m_cells.clear();
        m_all = false;
        for (const Box& b : boxes) {
            const glm::ivec3 lo = cellOf(b.min - m_grow), hi = cellOf(b.max + m_grow);
            if (glm::any(glm::greaterThan(hi - lo, glm::ivec3(16)))) { m_all = true; return; } // a huge box: retest all
            for (int x = lo.x; x <= hi.x; ++x)
                for (int y = lo.y; y <= hi.y; ++y)
                    for (int z = lo.z; z <= hi.z; ++z) m_cells.insert(key({x, y, z}));
        }
    }
    bool touches(const Box& b) const {
        if (m_all) return true;
        if (m_cells.empty()) return false;
        const glm::ivec3 lo = cellOf(b.min), hi = cellOf(b.max);
        if (glm::any(glm::greaterThan(hi - lo, glm::ivec3(16)))) return true;
        for (int x = lo.x; x <= hi.x; ++x)
            for (int y = lo.y; y <= hi.y; ++y)
                for (int z = lo.z; z <= hi.z; ++z)
                    if (m_cells.count(key({x, y, z}))) return true;
        return false;
    }

private:
    glm::ivec3 cellOf(const glm::dvec3& p) const { return glm::ivec3(glm::floor(p / m_cell)); }
    static std::uint64_t key(const glm::ivec3& c) {
        return (std::uint64_t(std::uint32_t(c.x) & 0x1fffff) << 42) | (std::uint64_t(std::uint32_t(c.y) & 0x1fffff) << 21) |
               std::uint64_t(std::uint32_t(c.z) & 0x1fffff);
    }
    double m_cell, m_grow;
    bool m_all = false;
    std::unordered_set<std::uint64_t> m_cells;
};

// Random points per surface and enforcement round (enforceBound).
constexpr size_t kEnforceSamples = 100000;

class Remesher {
public:
    Remesher(const TriMesh& input, const RemeshSettings& s, HalfedgeMesh& m, RemeshReport& r)
        : m_in(input), m_tree(input), m_s(s), m_m(m), m_r(r) {
        m_kappa = inputCurvature(input);
        m_bound = s.maxDistance > 0 ? s.maxDistance : 0.0;
        m_minEdge = s.minEdge > 0 ? s.minEdge : s.targetEdge / 4;
        m_maxEdge = s.maxEdge > 0 ? s.maxEdge : s.targetEdge;
        m_target.resize(m.vertexCount());
        tbb::parallel_for(0, m.vertexCount(), [&](int v) { m_target[v] = sizeAt(m_tree.closest(m_m.pos[v])); });
    }

    void markFeatures() {
        const double cosMax = std::cos(m_s.featureAngleDeg * M_PI / 180.0);
        for (int e = 0; e < m_m.edgeCount(); ++e) {
            if (m_m.edgeDeleted(e)) continue;
            if (m_m.isBoundaryEdge(e)) { m_m.edgeFeature[e] = 1; ++m_r.boundaryEdges; continue; }
            const glm::dvec3 n0 = glm::normalize(faceNormalRaw(m_m, m_m.face(2 * e))), n1 = glm::normalize(faceNormalRaw(m_m, m_m.face(2 * e + 1)));
            if (glm::dot(n0, n1) < cosMax) { m_m.edgeFeature[e] = 1; ++m_r.featureEdges; }
        }
        for (int v = 0; v < m_m.vertexCount(); ++v) {
            int n = 0;
            m_m.forOutgoing(v, [&](int h) { n += m_m.edgeFeature[h >> 1]; });
            m_m.vertexLock[v] = n == 0 ? 0 : n == 2 ? 1 : 2;
        }
    }

    void run() {
        for (int it = 0; it < m_s.iterations; ++it) {
            splitLong();
            collapseShort();
            equalizeValences();
            relax();
        }
        if (m_bound > 0) enforceBound();
        removeSlivers();
    }

    // Projection can put two vertices on the same input point (e.g. at a sharp corner of the input);
    // such zero-length edges are collapsed (topology and lock rules only: the geometry is unchanged).
    void removeSlivers() {
        const double tiny = 1e-6 * m_s.targetEdge;
        for (int e = 0; e < m_m.edgeCount(); ++e) {
            if (m_m.edgeDeleted(e) || length(2 * e) > tiny) continue;
            for (int h : {2 * e, 2 * e + 1}) {
                const int a = m_m.from(h);
                if (m_m.vertexLock[a] == 2 || (m_m.vertexLock[a] == 1 && !m_m.edgeFeature[h >> 1]) || !m_m.collapseOk(h)) continue;
                m_m.collapse(h);
                ++m_r.collapses;
                break;
            }
        }
    }

private:
    // Target edge length at a point of the input (remesh.h: chord with sagitta maxDistance/2).
    double sizeAt(const ClosestPoint& c) const {
        if (!m_s.adaptive) return m_s.targetEdge;
        const auto& f = m_in.faces[c.face];
        const double k = c.bary.x * m_kappa[f[0]] + c.bary.y * m_kappa[f[1]] + c.bary.z * m_kappa[f[2]];
        double l = m_maxEdge;
        if (m_bound > 0 && k > 0) {
            const double e = 0.5 * m_bound, r = 1.0 / k;
            l = 2.0 * std::sqrt(std::max(2 * r * e - e * e, 0.0));
        }
        return std::clamp(l, m_minEdge, m_maxEdge);
    }
    double edgeTarget(int h) const { return 0.5 * (m_target[m_m.from(h)] + m_target[m_m.to(h)]); }
    double length(int h) const { return glm::length(m_m.pos[m_m.to(h)] - m_m.pos[m_m.from(h)]); }
    double distToInput(const glm::dvec3& p) const { return std::sqrt(m_tree.closest(p).distance2); }

    void place(int v, const glm::dvec3& p) {
        const ClosestPoint c = m_tree.closest(p);
        m_m.pos[v] = c.point;
        if (m_tracking) {
            Box box;
            box.extend(c.point);
            m_m.forOutgoing(v, [&](int h) { box.extend(m_m.pos[m_m.to(h)]); });
            m_changed.push_back(box);
        }
        if (m_m.hasColor) m_m.color[v] = m_tree.colorAt(c);
        if (v >= int(m_target.size())) m_target.resize(v + 1);
        m_target[v] = sizeAt(c);
    }

    int split(int h) {
        const glm::dvec3 mid = 0.5 * (m_m.pos[m_m.from(h)] + m_m.pos[m_m.to(h)]);
        const bool feature = m_m.edgeFeature[h >> 1];
        const int v = m_m.splitEdge(h, mid);
        m_m.vertexLock[v] = feature ? 1 : 0;
        place(v, mid);
        ++m_r.splits;
        return v;
    }

    void splitLong() {
        for (int pass = 0; pass < 10; ++pass) {
            size_t n = 0;
            const int edges = m_m.edgeCount();
            for (int e = 0; e < edges; ++e) {
                if (m_m.edgeDeleted(e)) continue;
                if (length(2 * e) > 4.0 / 3.0 * edgeTarget(2 * e)) { split(2 * e); ++n; }
            }
            if (!n) break;
        }
    }

    bool collapseAllowed(int h) {
        const int a = m_m.from(h), b = m_m.to(h);
        const int la = m_m.vertexLock[a], lb = m_m.vertexLock[b];
        if (la == 2) return false;
        if (la == 1 && !(m_m.edgeFeature[h >> 1] && lb >= 1)) return false;
        if (la == 0 && m_m.isBoundaryVertex(a)) return false;
        if (!m_m.collapseOk(h)) return false;
        const glm::dvec3 pb = m_m.pos[b];
        if (la == 1 && m_bound > 0) {
            // Along a feature curve or boundary: a may go only if it lies within the bound of the
            // new curve edge b-x (x: a's other feature neighbour), so the curve keeps its shape.
            int x = -1;
            m_m.forOutgoing(a, [&](int o) { if (m_m.edgeFeature[o >> 1] && m_m.to(o) != b) x = m_m.to(o); });
            if (x >= 0) {
                const glm::dvec3 bx = m_m.pos[x] - pb, pa = m_m.pos[a];
                const double t = std::clamp(glm::dot(pa - pb, bx) / std::max(glm::dot(bx, bx), 1e-300), 0.0, 1.0);
                if (glm::length(pa - (pb + t * bx)) > 0.5 * m_bound) { ++m_r.collapsesRefused; return false; }
            }
        }
        const double maxLen = 4.0 / 3.0 * edgeTarget(h);
        bool ok = true, distanceRefused = false;
        m_m.forOutgoing(a, [&](int x) {
            if (!ok) return;
            const int w = m_m.to(x);
            if (w != b && glm::length(m_m.pos[w] - pb) > maxLen) ok = false;
            const int f = m_m.face(x);
            if (f < 0) return;
            const int y = m_m.next(x), c1 = m_m.to(x), c2 = m_m.to(y);
            if (c1 == b || c2 == b) return; // removed with the edge
            const glm::dvec3 before = glm::cross(m_m.pos[c1] - m_m.pos[a], m_m.pos[c2] - m_m.pos[a]);
            const glm::dvec3 after = glm::cross(m_m.pos[c1] - pb, m_m.pos[c2] - pb);
            const double la2 = glm::length(after);
            if (la2 <= 1e-14 || glm::dot(before, after) <= 0.2 * glm::length(before) * la2) { ok = false; return; }
            if (m_bound > 0) {
                const glm::dvec3 centroid = (pb + m_m.pos[c1] + m_m.pos[c2]) / 3.0;
                if (distToInput(centroid) > m_bound || distToInput(0.5 * (pb + m_m.pos[c1])) > m_bound) { ok = false; distanceRefused = true; }
            }
        });
        if (distanceRefused) ++m_r.collapsesRefused;
        return ok;
    }

    void collapseShort() {
        for (int pass = 0; pass < 4; ++pass) {
            size_t n = 0;
            for (int e = 0; e < m_m.edgeCount(); ++e) {
                if (m_m.edgeDeleted(e)) continue;
                int h = 2 * e;
                if (length(h) >= 4.0 / 5.0 * edgeTarget(h)) continue;
                // Remove the vertex that is freer; try the other direction if the first is refused.
                if (m_m.vertexLock[m_m.from(h)] > m_m.vertexLock[m_m.to(h)]) h ^= 1;
                if (!collapseAllowed(h)) {
                    h ^= 1;
                    if (!collapseAllowed(h)) continue;
                }
                m_m.collapse(h);
                ++m_r.collapses;
                ++n;
            }
            if (!n) break;
        }
    }

    int targetValence(int v) const { return m_m.isBoundaryVertex(v) ? 4 : 6; }

    void equalizeValences() {
        for (int e = 0; e < m_m.edgeCount(); ++e) {
            if (!m_m.flipOk(e)) continue;
            const int h = 2 * e, o = h + 1;
            const int a = m_m.from(h), b = m_m.to(h), c = m_m.to(m_m.next(h)), d = m_m.to(m_m.next(o));
            const int va = m_m.valence(a), vb = m_m.valence(b), vc = m_m.valence(c), vd = m_m.valence(d);
            auto dev = [&](int v, int val) { const int t = val - targetValence(v); return t * t; };
            const int before = dev(a, va) + dev(b, vb) + dev(c, vc) + dev(d, vd);
            const int after = dev(a, va - 1) + dev(b, vb - 1) + dev(c, vc + 1) + dev(d, vd + 1);
            if (after >= before) continue;
            // New faces (c, d, b) and (d, c, a) must keep the orientation of the old ones.
            const glm::dvec3 &pa = m_m.pos[a], &pb = m_m.pos[b], &pc = m_m.pos[c], &pd = m_m.pos[d];
            const glm::dvec3 n0 = glm::cross(pb - pa, pc - pa), n1 = glm::cross(pa - pb, pd - pb);
            const glm::dvec3 m0 = glm::cross(pd - pc, pb - pc), m1 = glm::cross(pc - pd, pa - pd);
            const glm::dvec3 navg = n0 + n1;
            if (glm::dot(m0, navg) <= 0 || glm::dot(m1, navg) <= 0 || glm::dot(m0, m1) <= 0.2 * glm::length(m0) * glm::length(m1)) continue;
            if (m_bound > 0 && distToInput(0.5 * (pc + pd)) > m_bound) { ++m_r.flipsRefused; continue; }
            if (m_tracking) {
                Box box;
                for (const glm::dvec3* q : {&pa, &pb, &pc, &pd}) box.extend(*q);
                m_changed.push_back(box);
            }
            m_m.flip(e);
            ++m_r.flips;
        }
    }

    void relax() {
        const int nv = m_m.vertexCount();
        std::vector<glm::dvec3> next(nv);
        std::vector<char> moved(nv, 0);
        tbb::parallel_for(0, nv, [&](int v) {
            if (m_m.vertexDeleted(v) || m_m.out(v) < 0 || m_m.vertexLock[v] != 0 || m_m.isBoundaryVertex(v)) return;
            glm::dvec3 q(0.0), n(0.0);
            double w = 0;
            m_m.forOutgoing(v, [&](int h) {
                // Area-weighted centroid of the one-ring (Botsch et al. 2010 §6.5.2 variant).
                q += m_m.pos[m_m.to(h)];
                w += 1;
                if (m_m.face(h) >= 0) n += faceNormalRaw(m_m, m_m.face(h));
            });
            if (w == 0) return;
            q /= w;
            const double ln = glm::length(n);
            if (ln <= 0) return;
            n /= ln;
            const glm::dvec3 p = m_m.pos[v], d = q - p;
            next[v] = p + (d - glm::dot(d, n) * n);
            moved[v] = 1;
        });
        tbb::parallel_for(0, nv, [&](int v) {
            if (!moved[v]) return;
            const ClosestPoint c = m_tree.closest(next[v]);
            m_m.pos[v] = c.point;
            if (m_m.hasColor) m_m.color[v] = m_tree.colorAt(c);
            m_target[v] = sizeAt(c);
        });
    }

    // Is p farther than the enforced bound from the input? (A yes/no query: most points are within.)
    bool beyondInput(const glm::dvec3& p) const { return !m_tree.within(p, m_enforce * m_enforce); }

    // Calls fn(p) at the stencil points of triangle (a, b, c): the barycentric grid (i, j, k) / n, i + j + k = n,
    // without the corners, with n = clamp(ceil(longest edge / spacing), 3, 64): the centroid and the
    // edge thirds at least, and a grid as fine as `spacing` on a long face (a hole's fan, a range scan's
    // grazing triangle). Stops when fn returns false.
    template <typename Fn> static void forStencil(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, double spacing, Fn&& fn) {
        const double longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
        const int n = std::clamp(int(std::ceil(longest / spacing)), 3, 64);
        for (int i = 0; i < n; ++i) // i = n is the corner a
            for (int j = 0; j <= n - i; ++j) {
                const int k = n - i - j;
                if (j == n || k == n) continue; // the corners b and c
                if (!fn((double(i) * a + double(j) * b + double(k) * c) / double(n))) return;
            }
    }

    // Moves vertex v to p (a point of the input) when none of its faces turns over or degenerates
    // (the collapse's test: the new normal within ~78 degrees of the old one). Feature and corner
    // vertices stay on their curves.
    bool tryMove(int v, const glm::dvec3& p) {
        if (m_m.vertexLock[v] != 0) return false;
        bool ok = true;
        m_m.forOutgoing(v, [&](int h) {
            if (!ok || m_m.face(h) < 0) return;
            const glm::dvec3 &b = m_m.pos[m_m.to(h)], &c = m_m.pos[m_m.to(m_m.next(h))];
            const glm::dvec3 before = glm::cross(b - m_m.pos[v], c - m_m.pos[v]), after = glm::cross(b - p, c - p);
            const double la = glm::length(after);
            if (la <= 1e-14 || glm::dot(before, after) <= 0.2 * glm::length(before) * la) ok = false;
        });
        if (ok) place(v, p);
        return ok;
    }

    // Enforcement of the bound (remesh.h): after the iterations, test both ways at every input vertex,
    // at the stencil of every face of the input and of the result and at fresh random points of both,
    // and refine where it fails:
    //   result -> input: a face whose stencil leaves the bound has its longest edge split (the new
    //     vertex projected onto the input);
    //   input -> result: the farthest offending input point of each result face becomes a vertex: a
    //     1-to-3 split at that point when it projects inside the face (the three new faces keep the
    //     orientation: their normals differ from the face's by a component along the face only), else
    //     the nearest edge is split and its new vertex moved there when no face turns over.
    // Until nothing fails or refineRounds is spent. The verification in remesh() is separate: random
    // points with a seed none of these rounds uses (surface_sample.h), so it does not test the points
    // enforced here.
    void enforceBound() {
        // Two-level stencil (forStencil): a coarse grid of about a third of the target edge on every face,
        // and around its points that come within half the bound of leaving it, a fine grid of twice the
        // bound; the stencil and the random points below are held to 90 % of the bound, a margin for what
        // rises between their points (issue 16: on the bunny at 0.05 mm, one grid of a quarter target edge
        // held to the bound itself still left 0.0584 mm between its points; the rippled square of
        // tests/master/remesh_test.cpp left 0.0502 without a margin, and the bumpy sphere of
        // tests/process 0.0351 against 0.0348 with a 95 % one).
        const double coarse = 0.34 * m_s.targetEdge, fine = 2.0 * m_bound, nearFrac = 0.5;
        m_enforce = 0.9 * m_bound;
        const double b2 = m_enforce * m_enforce, near2 = nearFrac * nearFrac * m_bound * m_bound;
        const size_t nv = m_in.positions.size(), nf = m_in.faces.size();
        // Calls test(p) on the fine grid of (a, b, c) when its coarse stencil comes nearer the bound than
        // nearFrac (the distance is only 1-Lipschitz: between coarse points it can rise by half their spacing
        // times the sine of the angle between the surfaces, issue 16).
        // The fine grid is tested only within one coarse spacing of the coarse points that came near.
        auto twoLevel = [&](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const AabbTree& to, auto&& test) {
            constexpr size_t kMaxNear = 32;
            std::array<glm::dvec3, kMaxNear> near;
            size_t count = 0;
            forStencil(a, b, c, coarse, [&](const glm::dvec3& p) {
                if (to.within(p, near2)) return true;
                if (count < kMaxNear) near[count] = p;
                ++count;
                return true;
            });
            if (!count) return;
            const double r2 = coarse * coarse;
            forStencil(a, b, c, fine, [&](const glm::dvec3& p) {
                bool nearby = count > kMaxNear; // too many to list: the whole fine grid
                for (size_t k = 0; k < std::min(count, kMaxNear) && !nearby; ++k) nearby = glm::dot(p - near[k], p - near[k]) <= r2;
                return !nearby || test(p);
            });
        };
        // After the first round only faces near what the last round changed can change their verdict: an
        // input point within the bound of an unchanged part of the result stays within it, and an
        // unchanged result face keeps its distance to the (fixed) input. Changed regions are kept as
        // cells of a grid (cell: the target edge), grown by twice the bound.
        ChangedCells cells(std::max(m_s.targetEdge, 4 * m_bound), 2 * m_bound);
        auto changed = [&](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
            Box box;
            box.extend(a), box.extend(b), box.extend(c);
            return cells.touches(box);
        };
        m_tracking = true;
        for (int round = 0; round < m_s.refineRounds; ++round) {
            std::vector<int> origin;
            const TriMesh cur = m_m.toTriMesh(&origin);
            const AabbTree curTree(cur);
            // Result -> input: the faces whose stencil leaves the bound; then input -> result: per result face,
            // the farthest input point beyond the bound that is closest to it (d2 > 0).
            struct Far { glm::dvec3 p{0.0}; double d2 = 0; int face = -1; };
            std::vector<Far> worst(m_m.faceCount());
            tbb::parallel_for(size_t(0), cur.faces.size(), [&](size_t i) {
                const auto& f = cur.faces[i];
                if (round > 0 && !changed(cur.positions[f[0]], cur.positions[f[1]], cur.positions[f[2]])) return;
                Far& w = worst[origin[i]];
                twoLevel(cur.positions[f[0]], cur.positions[f[1]], cur.positions[f[2]], m_tree, [&](const glm::dvec3& p) {
                    if (!beyondInput(p)) return true;
                    w.face = origin[i];
                    return false;
                });
            });
            // Input -> result: every input vertex, then every input face's stencil.
            std::vector<Far> far(nv + nf);
            tbb::parallel_for(size_t(0), nv + nf, [&](size_t i) {
                auto test = [&](const glm::dvec3& p) {
                    if (curTree.within(p, b2)) return true;
                    const ClosestPoint c = curTree.closest(p);
                    if (c.distance2 > far[i].d2) far[i] = {p, c.distance2, origin[c.face]};
                    return true;
                };
                if (i < nv) {
                    if (round == 0 || changed(m_in.positions[i], m_in.positions[i], m_in.positions[i])) test(m_in.positions[i]);
                    return;
                }
                const auto& f = m_in.faces[i - nv];
                if (round > 0 && !changed(m_in.positions[f[0]], m_in.positions[f[1]], m_in.positions[f[2]])) return;
                twoLevel(m_in.positions[f[0]], m_in.positions[f[1]], m_in.positions[f[2]], curTree, test);
            });
            // Random area-uniform points on both surfaces, drawn afresh each round with seeds of their own
            // (never the verification's, see remesh()): the patches the grids still miss between their points.
            const std::vector<glm::dvec3> inPts = areaUniformSamples(m_in, kEnforceSamples, 0xE4F00000ull + std::uint64_t(round));
            const std::vector<glm::dvec3> outPts = areaUniformSamples(cur, kEnforceSamples, 0xE4F10000ull + std::uint64_t(round));
            std::vector<Far> farRandom(inPts.size());
            std::vector<int> offRandom(outPts.size(), -1);
            tbb::parallel_for(size_t(0), inPts.size() + outPts.size(), [&](size_t i) {
                if (i < inPts.size()) {
                    if (curTree.within(inPts[i], b2)) return;
                    const ClosestPoint c = curTree.closest(inPts[i]);
                    farRandom[i] = {inPts[i], c.distance2, origin[c.face]};
                } else {
                    const glm::dvec3& q = outPts[i - inPts.size()];
                    if (beyondInput(q)) offRandom[i - inPts.size()] = origin[curTree.closest(q).face];
                }
            });
            for (int f : offRandom)
                if (f >= 0) worst[f].face = f;
            for (const std::vector<Far>* list : {&far, &farRandom})
                for (const Far& x : *list)
                    if (x.face >= 0 && x.d2 > worst[x.face].d2) worst[x.face] = x;
            size_t n = 0;
            m_changed.clear();
            const int faces = m_m.faceCount();
            for (int f = 0; f < faces; ++f) {
                if (m_m.faceDeleted(f)) continue;
                if (worst[f].face < 0) continue;
                if (worst[f].d2 > 0 && insertInputPoint(f, worst[f].p)) { ++n; continue; }
                // A result face off the input (or an input point that could not be inserted): split its
                // longest edge; the new vertex is projected onto the input.
                int h = m_m.faceHalfedge(f), best = h;
                for (int k = 0; k < 3; ++k, h = m_m.next(h)) if (length(h) > length(best)) best = h;
                if (length(best) < 1e-6) continue;
                split(best);
                ++m_r.refinementSplits;
                ++n;
            }
            m_r.refinementRounds = size_t(round + 1);
            if (!n) break;
            // A light relaxation-free flip pass keeps valences sane after the local refinement.
            equalizeValences();
            cells.assign(m_changed);
        }
        m_tracking = false;
    }

    // Makes the input point p (farther than the bound from the result, closest to face f) a vertex of f
    // (see enforceBound). f may have changed since p was found: its current corners decide.
    bool insertInputPoint(int f, const glm::dvec3& p) {
        const int h0 = m_m.faceHalfedge(f), h1 = m_m.next(h0), h2 = m_m.next(h1);
        const glm::dvec3 &a = m_m.pos[m_m.from(h0)], &b = m_m.pos[m_m.to(h0)], &c = m_m.pos[m_m.to(h1)];
        const ClosestPoint cp = closestPointOnTriangle(p, a, b, c);
        constexpr double kInside = 0.05; // barycentric margin: no sliver next to an edge
        if (cp.bary.x > kInside && cp.bary.y > kInside && cp.bary.z > kInside) {
            const int v = m_m.splitFace(f, p);
            place(v, p);
            ++m_r.refinementSplits;
            return true;
        }
        // The edge opposite the smallest barycentric coordinate (x: a, opposite edge b-c = h1).
        const int h = cp.bary.x <= cp.bary.y && cp.bary.x <= cp.bary.z ? h1 : cp.bary.y <= cp.bary.z ? h2 : h0;
        if (length(h) < 1e-6) return false;
        const int v = split(h);
        ++m_r.refinementSplits;
        tryMove(v, p);
        return true;
    }

    const TriMesh& m_in;
    AabbTree m_tree;
    const RemeshSettings& m_s;
    HalfedgeMesh& m_m;
    RemeshReport& m_r;
    std::vector<double> m_kappa, m_target;
    double m_bound = 0, m_enforce = 0, m_minEdge = 0, m_maxEdge = 0;
    // Enforcement rounds after the first retest only where the result changed (enforceBound).
    bool m_tracking = false;
    std::vector<Box> m_changed;
};

} // namespace

EdgeStats edgeStats(const TriMesh& mesh, double target) {
    EdgeStats s;
    std::unordered_set<std::uint64_t> seen;
    seen.reserve(mesh.faces.size() * 2);
    double sum = 0, sum2 = 0;
    size_t n = 0, within = 0;
    s.min = 1e300;
    std::vector<double> lengths;
    for (const auto& f : mesh.faces)
        for (int k = 0; k < 3; ++k) {
            std::uint32_t a = f[k], b = f[(k + 1) % 3];
            if (a > b) std::swap(a, b);
            if (!seen.insert((std::uint64_t(a) << 32) | b).second) continue;
            const double l = glm::length(mesh.positions[a] - mesh.positions[b]);
            lengths.push_back(l);
            sum += l;
            sum2 += l * l;
            s.min = std::min(s.min, l);
            s.max = std::max(s.max, l);
            ++n;
        }
    if (!n) return EdgeStats{};
    s.mean = sum / double(n);
    s.stddev = std::sqrt(std::max(sum2 / double(n) - s.mean * s.mean, 0.0));
    s.relStddev = s.mean > 0 ? s.stddev / s.mean : 0;
    const double t = target > 0 ? target : s.mean;
    for (double l : lengths) within += l >= 0.8 * t && l <= 4.0 / 3.0 * t;
    s.withinTarget = double(within) / double(n);
    return s;
}

Result<TriMesh> remesh(const TriMesh& input, const RemeshSettings& settings, RemeshReport* report) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!(settings.targetEdge > 0) || !std::isfinite(settings.targetEdge)) return makeError("remesh: target edge length must be positive");
    if (settings.minEdge < 0 || settings.maxEdge < 0 || (settings.maxEdge > 0 && settings.minEdge > settings.maxEdge))
        return makeError("remesh: minimum edge length exceeds the maximum");
    if (settings.iterations < 0 || settings.iterations > 100) return makeError("remesh: iterations must be 0-100");
    // Each split pass quadruples the faces until edges reach the target, so an absurd edge (--edge 1e-9)
    // exhausts memory instead of failing. An isotropic mesh of edge L has about A / (sqrt(3)/4 L^2)
    // faces (equilateral triangles); edges up to 4/3 of the longest target survive the splits (Botsch &
    // Kobbelt §3), so with that edge this is the fewest faces the result can have: refusing it above the
    // limit never refuses a remesh that would fit.
    {
        double area = 0;
        for (const auto& f : input.faces)
            area += 0.5 * glm::length(glm::cross(input.positions[f[1]] - input.positions[f[0]], input.positions[f[2]] - input.positions[f[0]]));
        const double longest = settings.adaptive && settings.maxEdge > 0 ? std::max(settings.maxEdge, settings.targetEdge) : settings.targetEdge;
        const double kept = 4.0 / 3.0 * longest;
        const double faces = area / (std::sqrt(3.0) / 4.0 * kept * kept);
        if (!(faces <= double(kMaxRemeshFaces)))
            return makeError("remesh: an edge length of " + formatNumber(longest) + " mm on a surface of " + formatNumber(area) +
                             " mm^2 would give about " + (faces < 1e15 ? std::to_string(std::llround(faces)) : formatNumber(faces)) + " faces, over the limit of " +
                             std::to_string(kMaxRemeshFaces) + " (choose a longer edge)");
    }
    auto hm = detail::HalfedgeMesh::build(input);
    if (!hm) return hm.error();
    RemeshReport local;
    RemeshReport& r = report ? *report : local;
    r = RemeshReport{};
    r.inputFaces = input.faces.size();
    r.maxDistance = settings.maxDistance;
    {
        Remesher rm(input, settings, *hm, r);
        rm.markFeatures();
        rm.run();
    }
    TriMesh out = hm->toTriMesh();
    if (out.faces.empty()) return makeError("remesh: nothing left");
    r.outputFaces = out.faces.size();
    r.outputVertices = out.positions.size();
    r.edges = edgeStats(out, settings.adaptive ? 0.0 : settings.targetEdge);
    // The verification (remesh.h): the distances are measured, not assumed.
    const AabbTree inTree(input), outTree(out);
    const DistanceStats io = distanceToSurface(input, outTree), oi = distanceToSurface(out, inTree);
    r.inputToOutputMax = io.max; r.inputToOutputMean = io.mean; r.inputToOutputRms = io.rms;
    r.outputToInputMax = oi.max; r.outputToInputMean = oi.mean; r.outputToInputRms = oi.rms;
    r.stencilBoundMet = settings.maxDistance <= 0 || (io.max <= settings.maxDistance && oi.max <= settings.maxDistance);
    // The dense, independent measurement decides (surface_sample.h): random area-uniform points on both
    // surfaces, with a seed of their own, not the points the enforcement tested.
    DenseDistanceSettings ds;
    ds.samples = settings.verifySamples;
    r.inputToOutputDense = denseDistanceToSurface(input, outTree, settings.maxDistance, ds);
    ds.seed ^= 0x9e3779b97f4a7c15ull;
    r.outputToInputDense = denseDistanceToSurface(out, inTree, settings.maxDistance, ds);
    r.boundMet = settings.maxDistance <= 0 ||
                 (r.inputToOutputDense.max <= settings.maxDistance && r.outputToInputDense.max <= settings.maxDistance);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

} // namespace vitrine::pipeline::master
