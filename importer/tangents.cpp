// MikkTSpace (Mikkelsen 2008, ch. 4), written from the thesis and the reference's documented behaviour;
// see tangents.h for the steps. Float arithmetic throughout, as in the reference, so that the results
// agree to the last few ulps rather than merely in direction.
#include "vitrine/tangents.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <tuple>
#include <unordered_map>

namespace vitrine {
namespace {

using glm::vec3;

bool notZero(float x) { return std::fabs(x) > FLT_MIN; }
bool notZero(const vec3& v) { return notZero(v.x) || notZero(v.y) || notZero(v.z); }
float length(const vec3& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }
vec3 normalise(const vec3& v) { return v * (1.0f / length(v)); }
float dot(const vec3& a, const vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
vec3 projectNormalised(const vec3& v, const vec3& n) { // onto the plane of n, normalised when non-zero
    const vec3 r = v - n * dot(n, v);
    return notZero(r) ? normalise(r) : r;
}

// Step 1: weld corners with identical attributes. -0 and +0 compare equal (the reference uses ==).
struct VertexKey {
    float v[8];
    bool operator==(const VertexKey& o) const {
        for (int i = 0; i < 8; ++i)
            if (!(v[i] == o.v[i]) && !(std::isnan(v[i]) && std::isnan(o.v[i]))) return false;
        return true;
    }
};
struct VertexKeyHash {
    size_t operator()(const VertexKey& k) const {
        size_t h = 1469598103934665603ull;
        for (float f : k.v) {
            if (f == 0.0f) f = 0.0f; // fold -0 into +0
            std::uint32_t b;
            std::memcpy(&b, &f, 4);
            h = (h ^ b) * 1099511628211ull;
        }
        return h;
    }
};

constexpr int kOrientPreserving = 1, kGroupWithAny = 2;

struct Tri {
    int neighbour[3] = {-1, -1, -1}; // across edge i (corner i to corner i+1)
    int group[3] = {-1, -1, -1};
    vec3 os{0.0f}, ot{0.0f};          // unit UV gradients, signed by orientation
    float magS = 0.0f, magT = 0.0f;
    int flags = kGroupWithAny;
};

struct Group {
    int vertex;       // the welded vertex the group is around
    bool orientPreserving;
    std::vector<int> faces;
};

struct Frame {
    vec3 os{1.0f, 0.0f, 0.0f};
    bool orientPreserving = false;
};

class Mikk {
public:
    Mikk(const std::vector<vec3>& p, const std::vector<vec3>& n, const std::vector<glm::vec2>& uv,
         const std::vector<std::uint32_t>& idx)
        : m_triCount(idx.size() / 3) {
        weld(p, n, uv, idx);
        splitDegenerate();
        initTriangles();
        buildNeighbours();
        buildGroups();
    }

    std::vector<glm::vec4> run() {
        std::vector<Frame> frame(m_triCount * 3); // by original corner
        generateFrames(frame);
        copyToDegenerate(frame);
        std::vector<glm::vec4> out(frame.size());
        // The reference's sign is for the UVs it was given; glTF's V points down the image (tangents.h).
        for (size_t c = 0; c < frame.size(); ++c) out[c] = glm::vec4(frame[c].os, frame[c].orientPreserving ? -1.0f : 1.0f);
        return out;
    }

private:
    void weld(const std::vector<vec3>& p, const std::vector<vec3>& n, const std::vector<glm::vec2>& uv,
              const std::vector<std::uint32_t>& idx) {
        std::unordered_map<VertexKey, int, VertexKeyHash> ids;
        m_cornerVertex.resize(m_triCount * 3);
        for (size_t c = 0; c < m_triCount * 3; ++c) {
            const std::uint32_t i = idx[c];
            const VertexKey k{{p[i].x, p[i].y, p[i].z, n[i].x, n[i].y, n[i].z, uv[i].x, uv[i].y}};
            auto [it, inserted] = ids.try_emplace(k, int(m_pos.size()));
            if (inserted) m_pos.push_back(p[i]), m_nrm.push_back(n[i]), m_uv.push_back(uv[i]);
            m_cornerVertex[c] = it->second;
        }
    }

    // Step 2: good triangles first in their original order, then the degenerate ones.
    void splitDegenerate() {
        std::vector<int> degenerate;
        for (size_t t = 0; t < m_triCount; ++t) {
            const vec3 &a = m_pos[m_cornerVertex[3 * t]], &b = m_pos[m_cornerVertex[3 * t + 1]],
                       &c = m_pos[m_cornerVertex[3 * t + 2]];
            (a == b || a == c || b == c ? degenerate : m_good).push_back(int(t));
        }
        m_degenerate = std::move(degenerate);
        m_tri.resize(m_good.size());
        m_list.resize(m_good.size() * 3);
        for (size_t f = 0; f < m_good.size(); ++f)
            for (int i = 0; i < 3; ++i) m_list[3 * f + i] = m_cornerVertex[3 * m_good[f] + i];
    }

    // Step 3, eq. 18/19 of the thesis: the gradients of position with respect to s and t.
    void initTriangles() {
        for (size_t f = 0; f < m_tri.size(); ++f) {
            Tri& tr = m_tri[f];
            const int i1 = m_list[3 * f], i2 = m_list[3 * f + 1], i3 = m_list[3 * f + 2];
            const float t21x = m_uv[i2].x - m_uv[i1].x, t21y = m_uv[i2].y - m_uv[i1].y;
            const float t31x = m_uv[i3].x - m_uv[i1].x, t31y = m_uv[i3].y - m_uv[i1].y;
            const vec3 d1 = m_pos[i2] - m_pos[i1], d2 = m_pos[i3] - m_pos[i1];
            const float area2 = t21x * t31y - t21y * t31x;
            const vec3 os = t31y * d1 - t21y * d2, ot = -t31x * d1 + t21x * d2;
            if (area2 > 0.0f) tr.flags |= kOrientPreserving;
            if (!notZero(area2)) continue;
            const float absArea = std::fabs(area2), lenS = length(os), lenT = length(ot);
            const float sign = area2 > 0.0f ? 1.0f : -1.0f;
            if (notZero(lenS)) tr.os = os * (sign / lenS);
            if (notZero(lenT)) tr.ot = ot * (sign / lenT);
            tr.magS = lenS / absArea;
            tr.magT = lenT / absArea;
            if (notZero(tr.magS) && notZero(tr.magT)) tr.flags &= ~kGroupWithAny;
        }
    }

    // Which edge of triangle f joins welded vertices a and b (in either order), and its direction.
    std::tuple<int, int, int> edgeOf(size_t f, int a, int b) const {
        const int* v = &m_list[3 * f];
        if (v[0] == a || v[0] == b) {
            if (v[1] == a || v[1] == b) return {0, v[0], v[1]};
            return {2, v[2], v[0]};
        }
        return {1, v[1], v[2]};
    }

    // Edges are paired with an opposite-direction edge over the same two welded vertices; on a
    // non-manifold edge, in order of triangle number, first come first paired.
    void buildNeighbours() {
        struct Edge {
            int lo, hi, f;
        };
        std::vector<Edge> edges;
        edges.reserve(m_tri.size() * 3);
        for (size_t f = 0; f < m_tri.size(); ++f)
            for (int i = 0; i < 3; ++i) {
                const int a = m_list[3 * f + i], b = m_list[3 * f + (i + 1) % 3];
                edges.push_back({std::min(a, b), std::max(a, b), int(f)});
            }
        std::sort(edges.begin(), edges.end(),
                  [](const Edge& x, const Edge& y) { return std::tie(x.lo, x.hi, x.f) < std::tie(y.lo, y.hi, y.f); });
        for (size_t i = 0; i < edges.size(); ++i) {
            const auto [ea, a0, a1] = edgeOf(edges[i].f, edges[i].lo, edges[i].hi);
            if (m_tri[edges[i].f].neighbour[ea] != -1) continue;
            for (size_t j = i + 1; j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi; ++j) {
                const auto [eb, b0, b1] = edgeOf(edges[j].f, edges[j].lo, edges[j].hi);
                if (b1 == a0 && b0 == a1 && m_tri[edges[j].f].neighbour[eb] == -1) {
                    m_tri[edges[i].f].neighbour[ea] = edges[j].f;
                    m_tri[edges[j].f].neighbour[eb] = edges[i].f;
                    break;
                }
            }
        }
    }

    int cornerOf(int f, int vertex) const {
        for (int i = 0; i < 3; ++i)
            if (m_list[3 * f + i] == vertex) return i;
        return -1;
    }

    // Step 4: flood the fan around a vertex over shared edges while the UV orientation agrees. A triangle
    // that groups with anything takes the orientation of the first group that reaches it.
    bool assign(int f, int g) {
        Tri& tr = m_tri[f];
        const int i = cornerOf(f, m_groups[g].vertex);
        if (i < 0) return false;
        if (tr.group[i] == g) return true;
        if (tr.group[i] != -1) return false;
        if ((tr.flags & kGroupWithAny) && tr.group[0] == -1 && tr.group[1] == -1 && tr.group[2] == -1)
            tr.flags = (tr.flags & ~kOrientPreserving) | (m_groups[g].orientPreserving ? kOrientPreserving : 0);
        if (((tr.flags & kOrientPreserving) != 0) != m_groups[g].orientPreserving) return false;
        m_groups[g].faces.push_back(f);
        tr.group[i] = g;
        const int left = tr.neighbour[i], right = tr.neighbour[(i + 2) % 3];
        if (left >= 0) assign(left, g);
        if (right >= 0) assign(right, g);
        return true;
    }

    void buildGroups() {
        for (size_t f = 0; f < m_tri.size(); ++f)
            for (int i = 0; i < 3; ++i) {
                Tri& tr = m_tri[f];
                if ((tr.flags & kGroupWithAny) || tr.group[i] != -1) continue;
                const int g = int(m_groups.size());
                m_groups.push_back({m_list[3 * f + i], (tr.flags & kOrientPreserving) != 0, {int(f)}});
                tr.group[i] = g;
                const int left = tr.neighbour[i], right = tr.neighbour[(i + 2) % 3];
                if (left >= 0) assign(left, g);
                if (right >= 0) assign(right, g);
            }
    }

    // Step 5: the angle-weighted average of the projected gradients of the given faces at `vertex`.
    vec3 evaluate(const std::vector<int>& faces, int vertex) const {
        vec3 os(0.0f);
        const vec3 n = m_nrm[vertex];
        for (int f : faces) {
            const Tri& tr = m_tri[f];
            if (tr.flags & kGroupWithAny) continue;
            const int i = cornerOf(f, vertex);
            const vec3 s = projectNormalised(tr.os, n);
            const vec3 p0 = m_pos[m_list[3 * f + (i + 2) % 3]], p1 = m_pos[m_list[3 * f + i]],
                       p2 = m_pos[m_list[3 * f + (i + 1) % 3]];
            const vec3 v1 = projectNormalised(p0 - p1, n), v2 = projectNormalised(p2 - p1, n);
            const float c = std::clamp(dot(v1, v2), -1.0f, 1.0f);
            os = os + s * float(std::acos(double(c)));
        }
        return notZero(os) ? normalise(os) : os;
    }

    void generateFrames(std::vector<Frame>& frame) const {
        // cos(180°) in float, as the reference computes its threshold.
        const float thresCos = float(std::cos(double(180.0f * float(M_PI) / 180.0f)));
        for (size_t g = 0; g < m_groups.size(); ++g) {
            const Group& group = m_groups[g];
            const vec3 n = m_nrm[group.vertex];
            std::vector<std::pair<std::vector<int>, vec3>> subgroups;
            for (int f : group.faces) {
                const Tri& tf = m_tri[f];
                const int i = std::find(tf.group, tf.group + 3, int(g)) - tf.group;
                const vec3 s = projectNormalised(tf.os, n), t = projectNormalised(tf.ot, n);
                std::vector<int> members;
                for (int o : group.faces) {
                    const Tri& to = m_tri[o];
                    const bool any = ((tf.flags | to.flags) & kGroupWithAny) != 0;
                    const vec3 s2 = projectNormalised(to.os, n), t2 = projectNormalised(to.ot, n);
                    if (any || o == f || (dot(s, s2) > thresCos && dot(t, t2) > thresCos)) members.push_back(o);
                }
                std::sort(members.begin(), members.end());
                auto it = std::find_if(subgroups.begin(), subgroups.end(), [&](const auto& sg) { return sg.first == members; });
                if (it == subgroups.end()) {
                    const vec3 os = evaluate(members, group.vertex);
                    subgroups.emplace_back(std::move(members), os);
                    it = subgroups.end() - 1;
                }
                frame[3 * m_good[f] + i] = {it->second, group.orientPreserving};
            }
        }
    }

    // Step 2 again: a degenerate triangle's corner copies the first good corner of its welded vertex.
    void copyToDegenerate(std::vector<Frame>& frame) const {
        if (m_degenerate.empty()) return;
        std::unordered_map<int, int> firstGood; // welded vertex -> original corner
        for (size_t f = 0; f < m_good.size(); ++f)
            for (int i = 0; i < 3; ++i) firstGood.try_emplace(m_list[3 * f + i], 3 * m_good[f] + i);
        for (int t : m_degenerate)
            for (int i = 0; i < 3; ++i) {
                auto it = firstGood.find(m_cornerVertex[3 * t + i]);
                if (it != firstGood.end()) frame[3 * t + i] = frame[it->second];
            }
    }

    size_t m_triCount;
    std::vector<int> m_cornerVertex;      // original corner -> welded vertex
    std::vector<vec3> m_pos, m_nrm;       // by welded vertex
    std::vector<glm::vec2> m_uv;
    std::vector<int> m_good, m_degenerate; // original triangle numbers
    std::vector<int> m_list;              // welded vertex per corner of the good triangles
    std::vector<Tri> m_tri;               // per good triangle
    std::vector<Group> m_groups;
};

glm::vec4 anyPerpendicular(const vec3& n) {
    const vec3 helper = std::abs(n.x) < 0.9f ? vec3(1, 0, 0) : vec3(0, 1, 0);
    const vec3 t = glm::cross(helper, n);
    return glm::vec4(notZero(t) ? glm::normalize(t) : vec3(1, 0, 0), 1.0f);
}

// The reference leaves a zero frame where a corner's faces give no usable gradient (every uv of its faces
// equal, or gradients that cancel); glTF 2.0 §3.7.2.1 requires unit XYZ tangents, and a normal map read
// through a zero frame is undefined. Such a corner gets a unit tangent perpendicular to its normal: the
// map there carries no direction anyway.
std::vector<glm::vec4> usableFrames(std::vector<glm::vec4> corner, const std::vector<vec3>& n, const std::vector<std::uint32_t>& idx) {
    for (size_t c = 0; c < corner.size(); ++c) {
        const vec3 t(corner[c]);
        if (!(glm::dot(t, t) > 1e-12f) || !std::isfinite(t.x + t.y + t.z)) {
            const float w = corner[c].w < 0 ? -1.0f : 1.0f;
            corner[c] = anyPerpendicular(n[idx[c]]);
            corner[c].w = w;
        }
    }
    return corner;
}

} // namespace

std::vector<glm::vec4> computeTangentsPerCorner(const std::vector<vec3>& p, const std::vector<vec3>& n,
                                                const std::vector<glm::vec2>& uv, const std::vector<std::uint32_t>& idx) {
    return Mikk(p, n, uv, idx).run();
}

std::vector<glm::vec4> computeTangents(const std::vector<vec3>& p, const std::vector<vec3>& n,
                                       const std::vector<glm::vec2>& uv, const std::vector<std::uint32_t>& idx) {
    const auto corner = usableFrames(computeTangentsPerCorner(p, n, uv, idx), n, idx);
    std::vector<glm::vec4> out(p.size());
    std::vector<char> state(p.size(), 0); // 0 unset, 1 from a degenerate triangle, 2 from a good one
    for (size_t c = 0; c < corner.size(); ++c) {
        const size_t t = c / 3;
        const vec3 &a = p[idx[3 * t]], &b = p[idx[3 * t + 1]], &d = p[idx[3 * t + 2]];
        const char s = (a == b || a == d || b == d) ? 1 : 2;
        if (state[idx[c]] < s) out[idx[c]] = corner[c], state[idx[c]] = s;
    }
    for (size_t v = 0; v < p.size(); ++v)
        if (!state[v]) out[v] = anyPerpendicular(n[v]);
    return out;
}

bool generateTangentsSplitting(asset::Primitive& p, int texCoord) {
    const auto& uv = texCoord == 1 ? p.uv1 : p.uv0;
    const size_t n = p.positions.size();
    if (p.normals.size() != n || uv.size() != n) return false;
    const auto corner = usableFrames(computeTangentsPerCorner(p.positions, p.normals, uv, p.indices), p.normals, p.indices);
    std::vector<glm::vec4> tangents(n);
    std::vector<char> set(n, 0);
    std::vector<std::vector<std::uint32_t>> copies(n); // extra vertices made from vertex v
    auto duplicate = [&p](std::uint32_t v) {
        auto dup = [v](auto& a) { if (!a.empty()) a.push_back(a[v]); };
        dup(p.positions), dup(p.normals), dup(p.uv0), dup(p.uv1), dup(p.colors);
        return std::uint32_t(p.positions.size() - 1);
    };
    for (size_t c = 0; c < corner.size(); ++c) {
        const std::uint32_t v = p.indices[c];
        if (!set[v]) {
            tangents[v] = corner[c], set[v] = 1;
            continue;
        }
        if (tangents[v] == corner[c]) continue;
        auto it = std::find_if(copies[v].begin(), copies[v].end(), [&](std::uint32_t w) { return tangents[w] == corner[c]; });
        if (it != copies[v].end()) {
            p.indices[c] = *it;
            continue;
        }
        const std::uint32_t w = duplicate(v);
        tangents.push_back(corner[c]);
        set.push_back(1);
        copies[v].push_back(w);
        copies.emplace_back();
        p.indices[c] = w;
    }
    for (size_t v = 0; v < n; ++v)
        if (!set[v]) tangents[v] = anyPerpendicular(p.normals[v]);
    p.tangents = std::move(tangents);
    return true;
}

} // namespace vitrine
