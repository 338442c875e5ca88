// Quadric-error edge-collapse decimation (Garland & Heckbert 1997); see decimate.h for the rules.
#include "vitrine/pipeline/derive/decimate.h"

#include "vitrine/colour.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>
#include <unordered_map>

namespace vitrine::pipeline::derive {
namespace {

using master::TriMesh;
using Face = std::array<std::uint32_t, 3>;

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
    // The minimiser, when A is well conditioned (its determinant not tiny against its scale).
    bool minimiser(glm::dvec3& out) const {
        const glm::dmat3 A(a00, a01, a02, a01, a11, a12, a02, a12, a22);
        const double det = glm::determinant(A), s = (a00 + a11 + a22) / 3.0;
        if (!(s > 0) || std::abs(det) < 1e-9 * s * s * s) return false;
        out = -(glm::inverse(A) * glm::dvec3(b0, b1, b2));
        return std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.z);
    }
};

Quadric operator+(Quadric a, const Quadric& b) { return a += b; }

glm::dvec3 triNormal(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) { return glm::cross(b - a, c - a); }

double quality(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    const double l = glm::dot(b - a, b - a) + glm::dot(c - b, c - b) + glm::dot(a - c, a - c);
    return l > 0 ? 2.0 * std::sqrt(3.0) * glm::length(triNormal(a, b, c)) / l : 0.0; // 4 sqrt3 * area / sum l^2
}

struct Candidate {
    double cost;
    std::uint32_t u, v; // u survives at `p`, v goes
    std::uint32_t stampU, stampV;
    bool operator<(const Candidate& o) const { return cost > o.cost; } // min-heap
};

class Decimator {
public:
    Decimator(const TriMesh& m, const DecimateSettings& s, DecimateReport& r)
        : m_s(s), m_r(r), m_pos(m.positions), m_col(m.hasColors() ? m.colors : std::vector<glm::vec4>{}), m_faces(m.faces) {}

    void run() {
        const size_t nv = m_pos.size(), nf = m_faces.size();
        m_alive.assign(nf, 1);
        m_live = nf;
        m_vf.assign(nv, {});
        for (std::uint32_t f = 0; f < nf; ++f)
            for (auto i : m_faces[f]) m_vf[i].push_back(f);
        m_q.assign(nv, Quadric{});
        m_boundary.assign(nv, 0);
        m_locked.assign(nv, 0);
        m_stamp.assign(nv, 0);
        m_n0.assign(nf, glm::dvec3(0.0));
        buildQuadrics();
        lockTips();
        for (const auto& [key, count] : m_edgeFaces) {
            (void)count;
            push(std::uint32_t(key >> 32), std::uint32_t(key & 0xffffffffu));
        }
        m_edgeFaces.clear();
        const size_t target = std::max<size_t>(m_s.targetTriangles, 1);
        while (m_live > target && !m_heap.empty()) {
            const Candidate c = m_heap.top();
            m_heap.pop();
            if (m_vf[c.u].empty() || m_vf[c.v].empty() || m_stamp[c.u] != c.stampU || m_stamp[c.v] != c.stampV) continue;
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
        std::vector<std::uint32_t> remap(m_pos.size(), UINT32_MAX);
        for (size_t f = 0; f < m_faces.size(); ++f) {
            if (!m_alive[f]) continue;
            Face g;
            for (int k = 0; k < 3; ++k) {
                const auto i = m_faces[f][k];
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
    static std::uint64_t key(std::uint32_t a, std::uint32_t b) {
        if (a > b) std::swap(a, b);
        return (std::uint64_t(a) << 32) | b;
    }

    void buildQuadrics() {
        std::vector<glm::dvec3> fn(m_faces.size());
        for (size_t f = 0; f < m_faces.size(); ++f) {
            const auto& t = m_faces[f];
            const glm::dvec3 n = triNormal(m_pos[t[0]], m_pos[t[1]], m_pos[t[2]]);
            const double len = glm::length(n);
            fn[f] = len > 0 ? n / len : glm::dvec3(0.0);
            m_n0[f] = fn[f];
            if (len <= 0) continue;
            const Quadric q = Quadric::plane(fn[f], -glm::dot(fn[f], m_pos[t[0]]), 0.5 * len); // area-weighted
            for (auto i : t) m_q[i] += q;
        }
        // Edges and their faces (first two; a third makes the edge non-manifold and it is treated as a boundary).
        std::unordered_map<std::uint64_t, std::array<std::uint32_t, 3>> edges; // face0, face1, count
        edges.reserve(m_faces.size() * 2);
        for (std::uint32_t f = 0; f < m_faces.size(); ++f)
            for (int k = 0; k < 3; ++k) {
                auto& e = edges[key(m_faces[f][k], m_faces[f][(k + 1) % 3])];
                if (e[2] < 2) e[e[2]] = f;
                ++e[2];
            }
        std::vector<colour::Vec3> lab;
        if (!m_col.empty()) {
            lab.resize(m_col.size());
            for (size_t i = 0; i < m_col.size(); ++i) lab[i] = colour::linearSrgbToLabD50({m_col[i].r, m_col[i].g, m_col[i].b});
        }
        const double cosFeature = std::cos(m_s.featureAngleDeg * M_PI / 180.0);
        for (const auto& [k, e] : edges) {
            m_edgeFaces[k] = e[2];
            const std::uint32_t a = std::uint32_t(k >> 32), b = std::uint32_t(k & 0xffffffffu);
            const glm::dvec3 ed = m_pos[b] - m_pos[a];
            const double l2 = glm::dot(ed, ed);
            if (l2 <= 0) continue;
            // GH97 §4.3: a plane through the edge, perpendicular to the face, keeps the vertex on the curve.
            auto constrain = [&](std::uint32_t f, double w) {
                glm::dvec3 m = glm::cross(ed, fn[f]);
                const double ml = glm::length(m);
                if (ml <= 0) return;
                m /= ml;
                const Quadric q = Quadric::plane(m, -glm::dot(m, m_pos[a]), w * l2);
                m_q[a] += q, m_q[b] += q;
            };
            if (e[2] != 2) {
                m_boundary[a] = m_boundary[b] = 1;
                ++m_r.boundaryEdges;
                constrain(e[0], m_s.boundaryWeight);
                continue;
            }
            if (glm::dot(fn[e[0]], fn[e[1]]) < cosFeature) {
                ++m_r.featureEdges;
                constrain(e[0], m_s.featureWeight), constrain(e[1], m_s.featureWeight);
            } else if (!lab.empty() && colour::deltaE2000(lab[a], lab[b]) > m_s.seamDeltaE) {
                ++m_r.seamEdges;
                constrain(e[0], m_s.seamWeight), constrain(e[1], m_s.seamWeight);
            }
        }
    }

    // Angle defect 2 pi - sum of corner angles (discrete Gaussian curvature, Meyer et al. 2003) on the
    // input: a spine's tip has a defect close to 2 pi.
    void lockTips() {
        if (!(m_s.tipAngleDefect > 0)) return; // 0: no locking at all
        std::vector<double> angle(m_pos.size(), 0.0);
        for (const auto& t : m_faces)
            for (int k = 0; k < 3; ++k) {
                const glm::dvec3 e1 = m_pos[t[(k + 1) % 3]] - m_pos[t[k]], e2 = m_pos[t[(k + 2) % 3]] - m_pos[t[k]];
                const double l = glm::length(e1) * glm::length(e2);
                if (l > 0) angle[t[k]] += std::acos(std::clamp(glm::dot(e1, e2) / l, -1.0, 1.0));
            }
        // On a boundary the same sum gives the geodesic turning angle pi - sum: a corner of the
        // boundary (turning more than the feature angle) is locked too, so outlines keep their corners.
        const double corner = m_s.featureAngleDeg * M_PI / 180.0;
        for (size_t i = 0; i < m_pos.size(); ++i) {
            if (m_vf[i].empty()) continue;
            const bool lock = m_boundary[i] ? M_PI - angle[i] > corner : 2 * M_PI - angle[i] > m_s.tipAngleDefect;
            if (lock) m_locked[i] = 1, ++m_r.lockedVertices;
        }
    }

    // Where u and v meet; may swap them so that u is the survivor. False: the edge may not collapse.
    bool place(std::uint32_t& u, std::uint32_t& v, glm::dvec3& p) const {
        if (m_locked[u] && m_locked[v]) return false;
        const Quadric q = m_q[u] + m_q[v];
        if (m_locked[v] || (m_boundary[v] && !m_boundary[u])) std::swap(u, v);
        if (m_locked[u] || (m_boundary[u] && !m_boundary[v])) {
            p = m_pos[u];
            return true;
        }
        const glm::dvec3 a = m_pos[u], b = m_pos[v], mid = 0.5 * (a + b);
        glm::dvec3 best = a;
        double bestCost = q.eval(a);
        for (const glm::dvec3& c : {b, mid})
            if (double e = q.eval(c); e < bestCost) bestCost = e, best = c;
        glm::dvec3 opt;
        // The minimiser only when it stays near the edge (a far optimum of a nearly flat region is
        // numerically meaningless and would stretch the neighbourhood).
        if (q.minimiser(opt) && glm::length(opt - mid) <= glm::length(b - a) && q.eval(opt) <= bestCost) best = opt;
        p = best;
        return true;
    }

    double cost(std::uint32_t u, std::uint32_t v) const {
        glm::dvec3 p;
        if (!place(u, v, p)) return -1;
        return (m_q[u] + m_q[v]).eval(p);
    }

    void push(std::uint32_t u, std::uint32_t v) {
        const double c = cost(u, v);
        if (c < 0) return;
        m_heap.push({c, u, v, m_stamp[u], m_stamp[v]});
    }

    bool has(const Face& f, std::uint32_t i) const { return f[0] == i || f[1] == i || f[2] == i; }

    void neighbours(std::uint32_t u, std::vector<std::uint32_t>& out) const {
        out.clear();
        for (auto f : m_vf[u])
            for (auto i : m_faces[f])
                if (i != u) out.push_back(i);
        std::sort(out.begin(), out.end());
        out.erase(std::unique(out.begin(), out.end()), out.end());
    }

    bool feasible(std::uint32_t u, std::uint32_t v, const glm::dvec3& p) {
        // Faces on the edge and their opposite vertices.
        std::vector<std::uint32_t>& opp = m_tmpA;
        opp.clear();
        for (auto f : m_vf[u])
            if (has(m_faces[f], v))
                for (auto i : m_faces[f])
                    if (i != u && i != v) opp.push_back(i);
        if (opp.empty() || opp.size() > 2) return ++m_r.refusedLink, false;
        if (opp.size() == 2 && m_boundary[u] && m_boundary[v]) return ++m_r.refusedLink, false; // would pinch the surface
        // Link condition.
        neighbours(u, m_tmpB);
        neighbours(v, m_tmpC);
        std::vector<std::uint32_t>& common = m_tmpD;
        common.clear();
        std::set_intersection(m_tmpB.begin(), m_tmpB.end(), m_tmpC.begin(), m_tmpC.end(), std::back_inserter(common));
        std::sort(opp.begin(), opp.end());
        if (common != opp) return ++m_r.refusedLink, false;
        // No vertex may be left with too few faces (a fin or a dangling triangle).
        for (auto w : opp)
            if (m_vf[w].size() <= (m_boundary[w] ? 1u : 3u)) return ++m_r.refusedLink, false;
        const size_t remaining = m_vf[u].size() + m_vf[v].size() - 2 * opp.size();
        if (remaining < (m_boundary[u] || m_boundary[v] ? 1u : 3u)) return ++m_r.refusedLink, false;
        // Normals and slivers (GH97 §6 "mesh inversion").
        const double cosMax = std::cos(m_s.maxNormalRotationDeg * M_PI / 180.0);
        for (std::uint32_t w : {u, v})
            for (auto f : m_vf[w]) {
                const Face& t = m_faces[f];
                if (has(t, u) && has(t, v)) continue;
                glm::dvec3 a = m_pos[t[0]], b = m_pos[t[1]], c = m_pos[t[2]];
                const glm::dvec3 n0 = triNormal(a, b, c);
                const double q0 = quality(a, b, c);
                (t[0] == w ? a : t[1] == w ? b : c) = p;
                const glm::dvec3 n1 = triNormal(a, b, c);
                const double l0 = glm::length(n0), l1 = glm::length(n1);
                if (!(l1 > 0)) return ++m_r.refusedFlip, false;
                if (l0 > 0 && glm::dot(n0, n1) < cosMax * l0 * l1) return ++m_r.refusedFlip, false;
                // Faces keep their identity through collapses, so a face may also not turn away from
                // the input's normal where it started: many small rotations can add up to a flip.
                if (glm::dot(m_n0[f], n1) <= 0) return ++m_r.refusedFlip, false;
                const double q1 = quality(a, b, c);
                if (q1 < m_s.minTriangleQuality && q1 < q0) return ++m_r.refusedFlip, false;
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
        auto erase = [&](std::uint32_t w, std::uint32_t f) {
            auto& l = m_vf[w];
            l.erase(std::remove(l.begin(), l.end(), f), l.end());
        };
        for (auto f : m_vf[v]) {
            Face& t = m_faces[f];
            if (has(t, u)) {
                m_alive[f] = 0;
                --m_live;
                for (auto i : t)
                    if (i != v) erase(i, f);
            } else {
                for (auto& i : t)
                    if (i == v) i = u;
                m_vf[u].push_back(f);
            }
        }
        m_vf[v].clear();
        m_vf[v].shrink_to_fit();
        ++m_stamp[u], ++m_stamp[v];
        ++m_r.collapses;
        neighbours(u, m_tmpB);
        for (auto w : m_tmpB) push(u, w);
    }

    const DecimateSettings& m_s;
    DecimateReport& m_r;
    std::vector<glm::dvec3> m_pos;
    std::vector<glm::vec4> m_col;
    std::vector<Face> m_faces;
    std::vector<char> m_alive, m_boundary, m_locked;
    size_t m_live = 0;
    std::vector<std::vector<std::uint32_t>> m_vf;
    std::vector<Quadric> m_q;
    std::vector<glm::dvec3> m_n0; // input face normals
    std::vector<std::uint32_t> m_stamp;
    std::unordered_map<std::uint64_t, std::uint32_t> m_edgeFaces;
    std::priority_queue<Candidate> m_heap;
    std::vector<std::uint32_t> m_tmpA, m_tmpB, m_tmpC, m_tmpD;
};

} // namespace

Result<TriMesh> decimate(const TriMesh& input, const DecimateSettings& settings, DecimateReport* report) {
    const auto t0 = std::chrono::steady_clock::now();
    DecimateReport local;
    DecimateReport& r = report ? *report : local;
    r = DecimateReport{};
    if (input.faces.empty()) return makeError("decimate: the mesh has no triangles");
    if (input.positions.size() >= UINT32_MAX) return makeError("decimate: too many vertices");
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
