// Quadric-error edge-collapse decimation (Garland & Heckbert 1997); see decimate.h for the rules.
#include "vitrine/pipeline/derive/decimate.h"

#include "decimate_heap.h"
#include "decimate_incidence.h"
#include "vitrine/colour.h"
#include "vitrine/pipeline/master/morton.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace vitrine::pipeline::derive {
namespace {

using master::TriMesh;
using Face = std::array<std::uint32_t, 3>;
// A face's corners and its unit normal on the input, side by side: the collapse checks read both for
// every face around the edge, so they share a cache line. The normal is only tested for its sign
// against a new normal: float is plenty.
struct FaceRec {
    Face v;
    glm::vec3 n0{0.0f};
    std::uint32_t operator[](int k) const { return v[size_t(k)]; }
    const std::uint32_t* begin() const { return v.data(); }
    const std::uint32_t* end() const { return v.data() + 3; }
};
using detail::Candidate;
using detail::CandidateHeap;

// Symmetric 4x4 quadric (GH97 §5): Q(p) = p^T A p + 2 b.p + c.
struct Quadric {
    double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0, b0 = 0, b1 = 0, b2 = 0, c = 0;
    // The plane n.x + d = 0 (n unit), weighted.
    static Quadric plane(const glm::dvec3& n, double d, double w) {
        Quadric q;
        q.a00 = w * n.x * n.x, q.a01 = w * n.x * n.y, q.a02 = w * n.x * n.z;
        q.a11 = w * n.y * n.y, q.a12 = w * n.y * n.z, q.a22 = w * n.z * n.z;
        q.b0 = w * n.x * d, q.b1 = w * n.y * d, q.b2 = w * n.z * d, q.c = w * d * d;
        return q;
    }
    Quadric& operator+=(const Quadric& o) {
        a00 += o.a00, a01 += o.a01, a02 += o.a02, a11 += o.a11, a12 += o.a12, a22 += o.a22;
        b0 += o.b0, b1 += o.b1, b2 += o.b2, c += o.c;
        return *this;
    }
    double eval(const glm::dvec3& p) const {
        const double v = a00 * p.x * p.x + a11 * p.y * p.y + a22 * p.z * p.z + 2 * (a01 * p.x * p.y + a02 * p.x * p.z + a12 * p.y * p.z) +
                         2 * (b0 * p.x + b1 * p.y + b2 * p.z) + c;
        return std::max(0.0, v);
    }
    // The minimiser, when A is well conditioned (its determinant not tiny against its scale): the
    // explicit cofactor inverse of the symmetric 3x3 A (Cramer's rule), -A^-1 b.
    bool minimiser(glm::dvec3& out) const {
        const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
        const double det = a00 * c00 + a01 * c01 + a02 * c02, s = (a00 + a11 + a22) / 3.0;
        if (!(s > 0) || std::abs(det) < 1e-9 * s * s * s) return false;
        const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
        const double k = -1.0 / det;
        out = glm::dvec3(c00 * b0 + c01 * b1 + c02 * b2, c01 * b0 + c11 * b1 + c12 * b2, c02 * b0 + c12 * b1 + c22 * b2) * k;
        return std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.z);
    }
};

Quadric operator+(Quadric a, const Quadric& b) { return a += b; }

glm::dvec3 triNormal(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) { return glm::cross(b - a, c - a); }

double quality(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const double l = glm::dot(b - a, b - a) + glm::dot(c - b, c - b) + glm::dot(a - c, a - c);
    return l > 0 ? 2.0 * std::sqrt(3.0) * glm::length(triNormal(a, b, c)) / l : 0.0; // 4 sqrt3 * area / sum l^2
}

class Decimator {
public:
    Decimator(const TriMesh& m, const DecimateSettings& s, DecimateReport& r) : m_s(s), m_r(r) { reorder(m); }

    void run() {
        const size_t nv = m_pos.size(), nf = m_faces.size();
        m_alive.assign(nf, 1);
        m_live = nf;
        m_vf.build(m_faces, nv);
        m_q.assign(nv, Quadric{});
        m_boundary.assign(nv, 0);
        m_locked.assign(nv, 0);
        m_mark.assign(nv, 0);
        {
            std::vector<detail::BigVector<EdgeFaces>> edges = buildQuadrics();
            lockTips();
            // Costs in vertex order (cache-friendly), written where the queue keeps its candidates;
            // then shuffled (fixed seed: deterministic), since equal costs (flat regions: many exact
            // zeros) pop in pool-slot order and must not sweep the mesh in vertex order.
            std::vector<size_t> start(edges.size() + 1, 0);
            for (size_t c = 0; c < edges.size(); ++c) start[c + 1] = start[c] + edges[c].size();
            const size_t total = start.back();
            detail::BigVector<Candidate> pool;
            pool.reserve(CandidateHeap::reserveFor(total));
            pool.resize(total);
            detail::BigVector<float> costs(total);
            tbb::parallel_for(size_t(0), edges.size(), [&](size_t c) {
                tbb::parallel_for(tbb::blocked_range<size_t>(0, edges[c].size(), 4096), [&](const tbb::blocked_range<size_t>& range) {
                    for (size_t e = range.begin(); e < range.end(); ++e) {
                        const std::uint32_t u = edges[c][e].a, v = edges[c][e].b;
                        pool[start[c] + e] = {u, v, 0, 0}, costs[start[c] + e] = float(cost(u, v));
                    }
                });
            });
            std::vector<detail::BigVector<EdgeFaces>>().swap(edges);
            size_t n = 0; // the edges that may collapse, in order
            for (size_t e = 0; e < total; ++e)
                if (!(costs[e] < 0)) pool[n] = pool[e], costs[n] = costs[e], ++n;
            pool.resize(n), costs.resize(n);
            std::mt19937_64 rng(0x5eed);
            for (size_t e = n; e > 1; --e) {
                const size_t k = rng() % e;
                std::swap(pool[e - 1], pool[k]), std::swap(costs[e - 1], costs[k]);
            }
            m_heap.assign(std::move(pool), costs);
        }
        const size_t target = std::max<size_t>(m_s.targetTriangles, 1);
        auto isStale = [&](const Candidate& c) { return m_vf.stamp(c.u) != c.stampU || m_vf.stamp(c.v) != c.stampV; };
        while (m_live > target && !m_heap.empty()) {
            // Most queued candidates go stale (each collapse re-queues the survivor's edges): purge
            // them in one pass once they outnumber the live edges (about 1.5 per face).
            if (m_heap.size() > 4 * m_live) m_heap.compact(isStale, [&](const Candidate& c) { m_vf.prefetch(c.u), m_vf.prefetch(c.v); });
            {
                // Its run was fetched during the last step (below): start on its face lists.
                const Candidate& n = m_heap.top();
                __builtin_prefetch(m_vf.faces(n.u).data()), __builtin_prefetch(m_vf.faces(n.v).data());
            }
            const Candidate c = m_heap.pop();
            m_heap.prefetchTop();
            if (isStale(c) || m_vf.empty(c.u) || m_vf.empty(c.v)) continue;
            // The next candidate (fetched meanwhile): start fetching what its checks read first, while
            // this one is placed, checked and collapsed.
            if (!m_heap.empty()) {
                const Candidate& n = m_heap.top();
                m_vf.prefetch(n.u), m_vf.prefetch(n.v);
                const char* qu = reinterpret_cast<const char*>(&m_q[n.u]);
                const char* qv = reinterpret_cast<const char*>(&m_q[n.v]);
                __builtin_prefetch(qu), __builtin_prefetch(qu + sizeof(Quadric) - 1);
                __builtin_prefetch(qv), __builtin_prefetch(qv + sizeof(Quadric) - 1);
            }
            glm::dvec3 p;
            std::uint32_t u = c.u, v = c.v;
            if (!place(u, v, p)) continue;
            if (!feasible(u, v, p)) continue;
            collapse(u, v, p);
        }
        m_r.reachedBudget = m_live <= target;
    }

    TriMesh result() const {
        TriMesh out;
        detail::BigVector<std::uint32_t> remap(m_pos.size(), UINT32_MAX);
        out.faces.reserve(m_live);
        for (size_t f = 0; f < m_faces.size(); ++f) {
            if (!m_alive[f]) continue;
            Face g;
            for (int k = 0; k < 3; ++k) {
                const auto i = m_faces[f].v[size_t(k)];
                if (remap[i] == UINT32_MAX) {
                    remap[i] = std::uint32_t(out.positions.size());
                    out.positions.push_back(m_pos[i]);
                    if (!m_col.empty()) out.colors.push_back(m_col[i]);
                }
                g[k] = remap[i];
            }
            out.faces.push_back(g);
        }
        return out;
    }

private:
    // Copies the mesh with its vertices in Morton (Z-curve) order of their position and its faces in
    // the order of their first vertex there: a collapse's neighbourhood then lies in a few cache lines
    // and pages instead of all over the arrays (the queue visits the surface in random order).
    void reorder(const TriMesh& m) {
        const size_t nv = m.positions.size(), nf = m.faces.size();
        const std::vector<std::uint32_t> order = master::mortonOrder(m.positions); // order[k]: input index
        detail::BigVector<std::uint32_t> newIndex(nv);
        for (std::uint32_t i = 0; i < nv; ++i) newIndex[order[i]] = i;
        m_pos.resize(nv);
        for (size_t i = 0; i < nv; ++i) m_pos[i] = m.positions[order[i]];
        if (m.hasColors()) {
            m_col.resize(nv);
            for (size_t i = 0; i < nv; ++i) m_col[i] = m.colors[order[i]];
        }
        // Faces: a counting sort by their smallest new vertex index (stable).
        detail::BigVector<std::uint32_t> start(nv + 1, 0);
        auto first = [&](const Face& t) { return std::min({newIndex[t[0]], newIndex[t[1]], newIndex[t[2]]}); };
        for (const auto& t : m.faces) ++start[first(t) + 1];
        for (size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
        m_faces.resize(nf);
        for (const auto& t : m.faces) m_faces[start[first(t)]++].v = {newIndex[t[0]], newIndex[t[1]], newIndex[t[2]]};
    }

    // Undirected edges (a < b) with their first two faces and their kind (0 plain, 1 boundary or
    // non-manifold, 2 sharp, 3 colour seam), found per vertex from its face list (no hash map): for
    // vertex a, the faces around it name each neighbour b > a once per shared face. In chunks of
    // vertices, in vertex order (not concatenated: that would be another pass over fresh memory).
    struct EdgeFaces {
        std::uint32_t a, b, f0, f1, count; // count: faces on the edge while collecting, then the kind
    };
    std::vector<detail::BigVector<EdgeFaces>> collectEdges(const detail::BigVector<glm::dvec3>& fn, const std::vector<colour::Vec3>& lab) const {
        const double cosFeature = std::cos(m_s.featureAngleDeg * M_PI / 180.0);
        const size_t nv = m_pos.size();
        // Big chunks (a few MiB of output each, on huge pages: first touches of fresh 4 KiB pages are
        // what small ones cost).
        constexpr size_t kChunk = 131072;
        std::vector<detail::BigVector<EdgeFaces>> chunks((nv + kChunk - 1) / kChunk);
        tbb::parallel_for(size_t(0), chunks.size(), [&](size_t c) {
            // The neighbours b > a, kept sorted by insertion (a handful per vertex: cheaper than a sort).
            std::vector<EdgeFaces> around;
            auto& out = chunks[c];
            out.reserve(3 * kChunk + kChunk / 4);
            for (size_t a = c * kChunk; a < std::min(nv, (c + 1) * kChunk); ++a) {
                around.clear();
                for (auto f : m_vf.faces(std::uint32_t(a)))
                    for (auto b : m_faces[f]) {
                        if (b <= a) continue;
                        size_t k = 0;
                        while (k < around.size() && around[k].b < b) ++k;
                        if (k < around.size() && around[k].b == b) {
                            if (around[k].count++ == 1) around[k].f1 = f;
                        } else {
                            around.insert(around.begin() + std::ptrdiff_t(k), EdgeFaces{std::uint32_t(a), b, f, f, 1});
                        }
                    }
                for (EdgeFaces& e : around) {
                    if (e.count != 2) e.count = 1;
                    else if (glm::dot(fn[e.f0], fn[e.f1]) < cosFeature) e.count = 2;
                    else if (!lab.empty() && colour::deltaE2000(lab[e.a], lab[e.b]) > m_s.seamDeltaE) e.count = 3;
                    else e.count = 0;
                }
                out.insert(out.end(), around.begin(), around.end());
            }
        });
        return chunks;
    }

    // The vertex quadrics and constraint planes; returns the edges (collectEdges()).
    std::vector<detail::BigVector<EdgeFaces>> buildQuadrics() {
        const size_t nf = m_faces.size(), nv = m_pos.size();
        detail::BigVector<glm::dvec3> fn(nf, glm::dvec3(0.0));
        detail::BigVector<double> area(nf, 0.0);
        tbb::parallel_for(tbb::blocked_range<size_t>(0, nf, 8192), [&](const tbb::blocked_range<size_t>& range) {
            for (size_t f = range.begin(); f < range.end(); ++f) {
                const auto& t = m_faces[f];
                const glm::dvec3 n = triNormal(m_pos[t[0]], m_pos[t[1]], m_pos[t[2]]);
                const double len = glm::length(n);
                if (len > 0) fn[f] = n / len, area[f] = 0.5 * len, m_faces[f].n0 = glm::vec3(fn[f]);
            }
        });
        // Each vertex sums its faces' area-weighted plane quadrics in its face-list order:
        // deterministic, no races.
        tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, 8192), [&](const tbb::blocked_range<size_t>& range) {
            for (size_t i = range.begin(); i < range.end(); ++i)
                for (auto f : m_vf.faces(std::uint32_t(i)))
                    if (area[f] > 0) m_q[i] += Quadric::plane(fn[f], -glm::dot(fn[f], m_pos[m_faces[f][0]]), area[f]);
        });
        detail::BigVector<double>().swap(area);
        // Edges, their faces (first two; a third makes the edge non-manifold and it is treated as a
        // boundary) and kinds, classified in parallel; then constraint planes are added in edge order.
        std::vector<colour::Vec3> lab;
        if (!m_col.empty()) {
            lab.resize(m_col.size());
            tbb::parallel_for(size_t(0), m_col.size(), [&](size_t i) { lab[i] = colour::linearSrgbToLabD50({m_col[i].r, m_col[i].g, m_col[i].b}); });
        }
        std::vector<detail::BigVector<EdgeFaces>> chunks = collectEdges(fn, lab);
        for (const auto& chunk : chunks)
            for (const EdgeFaces& e : chunk) {
                const std::uint32_t a = e.a, b = e.b, kind = e.count;
                if (kind == 0) continue;
                if (kind == 1)
                    m_boundary[a] = m_boundary[b] = 1, ++m_r.boundaryEdges;
                else if (kind == 2)
                    ++m_r.featureEdges;
                else
                    ++m_r.seamEdges;
                const glm::dvec3 ed = m_pos[b] - m_pos[a];
                const double l2 = glm::dot(ed, ed);
                if (l2 <= 0) continue;
                // GH97 §4.3: a plane through the edge, perpendicular to the face, keeps the vertex on the
                // curve.
                auto constrain = [&](std::uint32_t f, double w) {
                    glm::dvec3 m = glm::cross(ed, fn[f]);
                    const double ml = glm::length(m);
                    if (ml <= 0) return;
                    m /= ml;
                    const Quadric q = Quadric::plane(m, -glm::dot(m, m_pos[a]), w * l2);
                    m_q[a] += q, m_q[b] += q;
                };
                if (kind == 1)
                    constrain(e.f0, m_s.boundaryWeight);
                else if (kind == 2)
                    constrain(e.f0, m_s.featureWeight), constrain(e.f1, m_s.featureWeight);
                else
                    constrain(e.f0, m_s.seamWeight), constrain(e.f1, m_s.seamWeight);
            }
        return chunks;
    }

    // Angle defect 2 pi - sum of corner angles (discrete Gaussian curvature, Meyer et al. 2003) on the
    // input: a spine's tip has a defect close to 2 pi.
    void lockTips() {
        if (!(m_s.tipAngleDefect > 0)) return; // 0: no locking at all
        // On a boundary the same sum gives the geodesic turning angle pi - sum: a corner of the
        // boundary (turning more than the feature angle) is locked too, so outlines keep their corners.
        const double corner = m_s.featureAngleDeg * M_PI / 180.0;
        tbb::parallel_for(tbb::blocked_range<size_t>(0, m_pos.size(), 8192), [&](const tbb::blocked_range<size_t>& range) {
            std::vector<double> cosines;
            for (size_t i = range.begin(); i < range.end(); ++i) {
                if (m_vf.empty(std::uint32_t(i))) continue;
                // Locked when the angle sum is below this.
                const double below = m_boundary[i] ? M_PI - corner : 2 * M_PI - m_s.tipAngleDefect;
                // The corners' cosines; a lower bound of each angle first, acos(c) >= pi/2 (1 - c) for
                // c >= 0 (asin is convex there) and >= pi/2 - c below: most vertices are settled by it.
                cosines.clear();
                double bound = 0;
                for (auto f : m_vf.faces(std::uint32_t(i))) {
                    const auto& t = m_faces[f];
                    const int k = t[0] == i ? 0 : t[1] == i ? 1 : 2;
                    const glm::dvec3 e1 = m_pos[t[(k + 1) % 3]] - m_pos[i], e2 = m_pos[t[(k + 2) % 3]] - m_pos[i];
                    const double l = glm::length(e1) * glm::length(e2);
                    if (!(l > 0)) continue;
                    const double c = std::clamp(glm::dot(e1, e2) / l, -1.0, 1.0);
                    cosines.push_back(c);
                    bound += c >= 0 ? M_PI_2 * (1 - c) : M_PI_2 - c;
                }
                if (bound >= below * (1 + 1e-12) + 1e-12) continue;
                double angle = 0;
                for (const double c : cosines) angle += std::acos(c);
                if (m_boundary[i] ? M_PI - angle > corner : 2 * M_PI - angle > m_s.tipAngleDefect) m_locked[i] = 1;
            }
        });
        for (auto l : m_locked) m_r.lockedVertices += l ? 1 : 0;
    }

    // Where u and v meet; may swap them so that u is the survivor; *cost (when given) is the merged
    // quadric's error there. False: the edge may not collapse.
    bool place(std::uint32_t& u, std::uint32_t& v, glm::dvec3& p, double* cost = nullptr) const {
        if (m_locked[u] && m_locked[v]) return false;
        if (m_locked[v] || (m_boundary[v] && !m_boundary[u])) std::swap(u, v);
        const Quadric q = m_q[u] + m_q[v];
        if (m_locked[u] || (m_boundary[u] && !m_boundary[v])) {
            p = m_pos[u];
            if (cost) *cost = q.eval(p);
            return true;
        }
        const glm::dvec3 a = m_pos[u], b = m_pos[v], mid = 0.5 * (a + b);
        // The minimiser when it stays near the edge (a far optimum of a nearly flat region is
        // numerically meaningless and would stretch the neighbourhood); it minimises the quadric, so
        // the ends and the midpoint need no evaluation then (unless rounding makes one better).
        glm::dvec3 opt;
        const bool near = q.minimiser(opt) && glm::dot(opt - mid, opt - mid) <= glm::dot(b - a, b - a);
        const double optCost = near ? q.eval(opt) : 0.0;
        if (near && optCost <= 0.0) {
            p = opt;
            if (cost) *cost = 0.0;
            return true;
        }
        glm::dvec3 best = a;
        double bestCost = q.eval(a);
        for (const glm::dvec3& c : {b, mid})
            if (double e = q.eval(c); e < bestCost) bestCost = e, best = c;
        if (near && optCost <= bestCost) bestCost = optCost, best = opt;
        p = best;
        if (cost) *cost = bestCost;
        return true;
    }

    double cost(std::uint32_t u, std::uint32_t v) const {
        glm::dvec3 p;
        double c;
        return place(u, v, p, &c) ? c : -1;
    }

    void push(std::uint32_t u, std::uint32_t v) {
        const double c = cost(u, v);
        if (c < 0) return;
        m_heap.push(float(c), {u, v, m_vf.stamp(u), m_vf.stamp(v)});
    }

    static bool has(const Face& f, std::uint32_t i) { return f[0] == i || f[1] == i || f[2] == i; }

    // Marks the neighbours of u (the vertices of its faces, u excepted) with a fresh epoch: the link
    // test and the re-queueing after a collapse then need no sorted neighbour lists.
    std::uint32_t markNeighbours(std::uint32_t u) {
        if (++m_epoch == 0) std::fill(m_mark.begin(), m_mark.end(), 0), m_epoch = 1;
        for (auto f : m_vf.faces(u))
            for (auto i : m_faces[f])
                if (i != u) m_mark[i] = m_epoch, __builtin_prefetch(&m_pos[i]); // for the flip tests
        return m_epoch;
    }

    bool feasible(std::uint32_t u, std::uint32_t v, const glm::dvec3& p) {
        // Faces on the edge and their opposite vertices.
        std::uint32_t opp[2];
        size_t nOpp = 0;
        for (std::uint32_t w : {u, v})
            for (auto f : m_vf.faces(w)) __builtin_prefetch(&m_faces[f]); // all in flight at once
        for (auto f : m_vf.faces(u))
            if (has(m_faces[f].v, v))
                for (auto i : m_faces[f])
                    if (i != u && i != v) {
                        if (nOpp == 2) return ++m_r.refusedLink, false;
                        opp[nOpp++] = i;
                    }
        if (nOpp == 0 || (nOpp == 2 && opp[0] == opp[1])) return ++m_r.refusedLink, false;
        if (nOpp == 2 && m_boundary[u] && m_boundary[v]) return ++m_r.refusedLink, false; // would pinch the surface
        for (size_t k = 0; k < nOpp; ++k) m_vf.prefetch(opp[k]); // their counts are read below
        // Link condition: every common neighbour of u and v is one of the opposite vertices.
        const std::uint32_t epoch = markNeighbours(u);
        for (auto f : m_vf.faces(v))
            for (auto i : m_faces[f])
                if (i != u && i != v && m_mark[i] == epoch && i != opp[0] && (nOpp < 2 || i != opp[1])) return ++m_r.refusedLink, false;
                else __builtin_prefetch(&m_pos[i]);
        // No vertex may be left with too few faces (a fin or a dangling triangle).
        for (size_t k = 0; k < nOpp; ++k) {
            if (m_vf.count(opp[k]) <= (m_boundary[opp[k]] ? 1u : 3u)) return ++m_r.refusedLink, false;
            __builtin_prefetch(m_vf.faces(opp[k]).data()); // a collapse removes a face from their lists
        }
        const size_t remaining = m_vf.count(u) + m_vf.count(v) - 2 * nOpp;
        if (remaining < (m_boundary[u] || m_boundary[v] ? 1u : 3u)) return ++m_r.refusedLink, false;
        // Normals and slivers (GH97 §6 "mesh inversion").
        for (std::uint32_t w : {u, v})
            for (auto f : m_vf.faces(w)) {
                const Face& t = m_faces[f].v;
                if (has(t, u) && has(t, v)) continue;
                glm::dvec3 a = m_pos[t[0]], b = m_pos[t[1]], c = m_pos[t[2]];
                const glm::dvec3 n0 = triNormal(a, b, c);
                (t[0] == w ? a : t[1] == w ? b : c) = p;
                const glm::dvec3 n1 = triNormal(a, b, c);
                // Squared lengths: one square root per face, not three.
                const double l0s = glm::dot(n0, n0), l1s = glm::dot(n1, n1);
                if (!(l1s > 0)) return ++m_r.refusedFlip, false;
                if (l0s > 0 && glm::dot(n0, n1) < m_cosMax * std::sqrt(l0s * l1s)) return ++m_r.refusedFlip, false;
                // Faces keep their identity through collapses, so a face may also not turn away from
                // the input's normal where it started: many small rotations can add up to a flip.
                if (glm::dot(glm::dvec3(m_faces[f].n0), n1) <= 0) return ++m_r.refusedFlip, false;
                // quality() < minTriangleQuality, i.e. 2 sqrt3 |n1| < min * sum l^2, squared.
                const double l = glm::dot(b - a, b - a) + glm::dot(c - b, c - b) + glm::dot(a - c, a - c);
                if (m_minQuality > 0 && 12.0 * l1s < m_minQuality * m_minQuality * l * l &&
                    quality(a, b, c) < quality(m_pos[t[0]], m_pos[t[1]], m_pos[t[2]]))
                    return ++m_r.refusedFlip, false;
            }
        return true;
    }

    void collapse(std::uint32_t u, std::uint32_t v, const glm::dvec3& p) {
        if (!m_col.empty()) {
            const glm::dvec3 e = m_pos[v] - m_pos[u];
            const double l2 = glm::dot(e, e);
            const float t = l2 > 0 ? float(std::clamp(glm::dot(p - m_pos[u], e) / l2, 0.0, 1.0)) : 0.0f;
            m_col[u] = (1.0f - t) * m_col[u] + t * m_col[v];
        }
        m_pos[u] = p;
        m_q[u] += m_q[v];
        m_boundary[u] |= m_boundary[v];
        m_locked[u] |= m_locked[v];
        // u keeps its faces but the edge's, then takes v's others; the edge's faces also leave the
        // opposite vertices' lists.
        m_scratch.clear();
        for (auto f : m_vf.faces(u))
            if (!has(m_faces[f].v, v)) m_scratch.push_back(f);
        for (auto f : m_vf.faces(v)) {
            Face& t = m_faces[f].v;
            if (has(t, u)) {
                m_alive[f] = 0;
                --m_live;
                for (auto i : t)
                    if (i != u && i != v) m_vf.remove(i, f);
            } else {
                for (auto& i : t)
                    if (i == v) i = u;
                m_scratch.push_back(f);
            }
        }
        m_vf.assign(u, m_scratch, v);
        m_vf.bumpStamp(u), m_vf.bumpStamp(v);
        ++m_r.collapses;
        // Re-queue every edge of u once (a neighbour appears in two faces; the epoch mark dedups).
        if (++m_epoch == 0) std::fill(m_mark.begin(), m_mark.end(), 0), m_epoch = 1;
        // The neighbours are gathered first and their quadrics and positions fetched together: the
        // cost evaluations then wait for memory once, not once per neighbour.
        m_scratch.clear();
        for (auto f : m_vf.faces(u))
            for (auto w : m_faces[f])
                if (w != u && m_mark[w] != m_epoch) {
                    m_mark[w] = m_epoch, m_scratch.push_back(w);
                    const char* q = reinterpret_cast<const char*>(&m_q[w]);
                    __builtin_prefetch(q), __builtin_prefetch(q + sizeof(Quadric) - 1), __builtin_prefetch(&m_pos[w]);
                }
        for (auto w : m_scratch) push(u, w);
    }

    const DecimateSettings& m_s;
    DecimateReport& m_r;
    const double m_cosMax = std::cos(m_s.maxNormalRotationDeg * M_PI / 180.0);
    const double m_minQuality = m_s.minTriangleQuality;
    detail::BigVector<glm::dvec3> m_pos;
    detail::BigVector<glm::vec4> m_col;
    detail::BigVector<FaceRec> m_faces;
    detail::BigVector<char> m_alive, m_boundary, m_locked;
    size_t m_live = 0;
    detail::VertexFaces m_vf;
    std::vector<std::uint32_t> m_scratch; // u's new face list in collapse()
    detail::BigVector<Quadric> m_q;
    detail::BigVector<std::uint32_t> m_mark; // neighbour marks (see markNeighbours)
    std::uint32_t m_epoch = 0;
    CandidateHeap m_heap;
};

} // namespace

Result<TriMesh> decimate(const TriMesh& input, const DecimateSettings& settings, DecimateReport* report) {
    const auto t0 = std::chrono::steady_clock::now();
    DecimateReport local;
    DecimateReport& r = report ? *report : local;
    r = DecimateReport{};
    if (input.faces.empty()) return makeError("decimate: the mesh has no triangles");
    if (input.positions.size() >= UINT32_MAX) return makeError("decimate: too many vertices");
    // Face ids, face-list pool positions (up to twice the 3 corners per face) and queue slots (up to
    // about 6 per face) are 32-bit.
    if (input.faces.size() > UINT32_MAX / 8) return makeError("decimate: too many triangles");
    for (const auto& p : input.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return makeError("decimate: non-finite vertex coordinate");
    for (const auto& f : input.faces)
        for (auto i : f)
            if (i >= input.positions.size()) return makeError("decimate: face index out of range");
    r.inputTriangles = input.faces.size();
    TriMesh out;
    if (settings.targetTriangles == 0 || settings.targetTriangles >= input.faces.size()) {
        out = input;
        master::compactVertices(out);
    } else {
        Decimator d(input, settings, r);
        d.run();
        out = d.result();
    }
    r.outputTriangles = out.faces.size();
    r.outputVertices = out.positions.size();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

} // namespace vitrine::pipeline::derive
