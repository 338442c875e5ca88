// Scan repair. Each step is a pass over indexed faces with hash maps keyed by vertex pairs; the
// result is the input for the half-edge remesher, which needs an oriented 2-manifold.
#include "vitrine/pipeline/master/repair.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace vitrine::pipeline::master {
namespace {

using Face = std::array<std::uint32_t, 3>;

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(a) << 32) | b;
}
std::uint64_t directedKey(std::uint32_t a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; }

struct PosHash {
    size_t operator()(const glm::dvec3& p) const {
        std::hash<double> h;
        return h(p.x + 0.0) ^ (h(p.y + 0.0) * 31) ^ (h(p.z + 0.0) * 1000003); // +0.0 folds -0 into +0
    }
};

struct UnionFind {
    std::vector<std::uint32_t> parent;
    explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

size_t weld(TriMesh& m, double tol) {
    std::vector<std::uint32_t> remap(m.positions.size());
    size_t merged = 0;
    if (tol <= 0) {
        std::unordered_map<glm::dvec3, std::uint32_t, PosHash> ids;
        ids.reserve(m.positions.size());
        for (size_t i = 0; i < m.positions.size(); ++i) {
            auto [it, ins] = ids.try_emplace(m.positions[i], std::uint32_t(i));
            remap[i] = it->second;
            merged += !ins;
        }
    } else {
        // Grid hashing with cell = tol: candidates are in the 27 neighbouring cells.
        std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
        auto cell = [&](const glm::dvec3& p) { return glm::ivec3(glm::floor(p / tol)); };
        auto key = [](glm::ivec3 c) { return (std::uint64_t(std::uint32_t(c.x) & 0x1FFFFF) << 42) | (std::uint64_t(std::uint32_t(c.y) & 0x1FFFFF) << 21) | (std::uint32_t(c.z) & 0x1FFFFF); };
        for (size_t i = 0; i < m.positions.size(); ++i) {
            const glm::ivec3 c = cell(m.positions[i]);
            std::uint32_t found = std::uint32_t(i);
            for (int dx = -1; dx <= 1 && found == i; ++dx)
                for (int dy = -1; dy <= 1 && found == i; ++dy)
                    for (int dz = -1; dz <= 1 && found == i; ++dz) {
                        auto it = grid.find(key(c + glm::ivec3(dx, dy, dz)));
                        if (it == grid.end()) continue;
                        for (auto j : it->second)
                            if (glm::length(m.positions[j] - m.positions[i]) <= tol) { found = j; break; }
                    }
            remap[i] = found;
            if (found == i) grid[key(c)].push_back(std::uint32_t(i));
            else ++merged;
        }
    }
    for (auto& f : m.faces)
        for (auto& v : f) v = remap[v];
    return merged;
}

// Splits non-manifold edges and vertices: faces around each vertex are grouped into fans connected
// through shared edges (for an edge with more than two faces, only its first two); every fan after the first gets
// its own copy of the vertex. Faces beyond the first two on an edge are thereby detached.
void splitNonManifold(TriMesh& m, RepairReport& r) {
    std::unordered_map<std::uint64_t, std::uint32_t> edgeFaces;
    edgeFaces.reserve(m.faces.size() * 2);
    for (const auto& f : m.faces)
        for (int k = 0; k < 3; ++k) ++edgeFaces[edgeKey(f[k], f[(k + 1) % 3])];
    for (auto& [k, n] : edgeFaces) r.nonManifoldEdges += n > 2;
    // Faces per vertex.
    const size_t nv = m.positions.size();
    std::vector<std::uint32_t> start(nv + 1, 0), list(m.faces.size() * 3);
    for (const auto& f : m.faces)
        for (auto v : f) ++start[v + 1];
    for (size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t fi = 0; fi < m.faces.size(); ++fi)
        for (auto v : m.faces[fi]) list[fill[v]++] = std::uint32_t(fi);
    // Which faces on each manifold-edge are adjacent: first two faces per edge.
    std::unordered_map<std::uint64_t, std::array<std::uint32_t, 2>> pairs;
    pairs.reserve(edgeFaces.size());
    for (size_t fi = 0; fi < m.faces.size(); ++fi)
        for (int k = 0; k < 3; ++k) {
            const auto key = edgeKey(m.faces[fi][k], m.faces[fi][(k + 1) % 3]);
            if (edgeFaces[key] < 2) continue;
            // On a non-manifold edge the first two faces stay joined; the others are detached.
            auto [it, ins] = pairs.try_emplace(key, std::array<std::uint32_t, 2>{std::uint32_t(fi), ~0u});
            if (!ins && it->second[1] == ~0u) it->second[1] = std::uint32_t(fi);
        }
    std::vector<std::uint32_t> fanOf;
    for (std::uint32_t v = 0; v < nv; ++v) {
        const std::uint32_t b = start[v], e = start[v + 1];
        if (e - b <= 1) continue;
        // Union faces around v that share a manifold edge incident to v.
        fanOf.assign(e - b, 0);
        std::iota(fanOf.begin(), fanOf.end(), 0u);
        auto find = [&](std::uint32_t x) { while (fanOf[x] != x) x = fanOf[x] = fanOf[fanOf[x]]; return x; };
        for (std::uint32_t i = b; i < e; ++i) {
            const Face& f = m.faces[list[i]];
            for (auto w : f) {
                if (w == v) continue;
                auto it = pairs.find(edgeKey(v, w));
                if (it == pairs.end()) continue;
                if (it->second[0] != list[i] && it->second[1] != list[i]) continue; // a detached page
                const std::uint32_t other = it->second[0] == list[i] ? it->second[1] : it->second[0];
                for (std::uint32_t j = b; j < e; ++j)
                    if (list[j] == other) { fanOf[find(i - b)] = find(j - b); break; }
            }
        }
        std::unordered_map<std::uint32_t, std::uint32_t> copyOfFan;
        for (std::uint32_t i = b; i < e; ++i) {
            const std::uint32_t root = find(i - b);
            if (copyOfFan.empty()) copyOfFan[root] = v;
            auto it = copyOfFan.find(root);
            std::uint32_t target;
            if (it != copyOfFan.end()) target = it->second;
            else {
                target = std::uint32_t(m.positions.size());
                m.positions.push_back(m.positions[v]);
                if (!m.colors.empty()) m.colors.push_back(m.colors[v]);
                copyOfFan[root] = target;
                ++r.nonManifoldVertexSplits;
            }
            if (target != v)
                for (auto& x : m.faces[list[i]]) if (x == v) x = target;
        }
    }
}

// Breadth-first orientation over edge-adjacent faces (manifold after splitNonManifold); then closed
// components with negative signed volume are reversed so that normals face outward.
void orient(TriMesh& m, RepairReport& r, std::vector<std::uint32_t>& componentOf, size_t& components) {
    std::unordered_map<std::uint64_t, std::array<std::uint32_t, 2>> adj;
    adj.reserve(m.faces.size() * 2);
    for (size_t fi = 0; fi < m.faces.size(); ++fi)
        for (int k = 0; k < 3; ++k) {
            auto [it, ins] = adj.try_emplace(edgeKey(m.faces[fi][k], m.faces[fi][(k + 1) % 3]), std::array<std::uint32_t, 2>{std::uint32_t(fi), ~0u});
            if (!ins) it->second[1] = std::uint32_t(fi);
        }
    componentOf.assign(m.faces.size(), ~0u);
    components = 0;
    std::vector<std::uint32_t> queue;
    for (size_t seed = 0; seed < m.faces.size(); ++seed) {
        if (componentOf[seed] != ~0u) continue;
        const auto c = std::uint32_t(components++);
        componentOf[seed] = c;
        queue.assign(1, std::uint32_t(seed));
        for (size_t qi = 0; qi < queue.size(); ++qi) {
            const Face f = m.faces[queue[qi]];
            for (int k = 0; k < 3; ++k) {
                const auto& pr = adj[edgeKey(f[k], f[(k + 1) % 3])];
                const std::uint32_t g = pr[0] == queue[qi] ? pr[1] : pr[0];
                if (g == ~0u || componentOf[g] != ~0u) continue;
                // Consistent neighbours traverse the shared edge in opposite directions.
                Face& h = m.faces[g];
                bool same = false;
                for (int j = 0; j < 3; ++j) same |= h[j] == f[k] && h[(j + 1) % 3] == f[(k + 1) % 3];
                if (same) { std::swap(h[1], h[2]); ++r.flippedFaces; }
                componentOf[g] = c;
                queue.push_back(g);
            }
        }
    }
    // Outward: closed components (no boundary edge) with negative volume are reversed.
    std::vector<double> volume(components, 0.0);
    std::vector<char> open(components, 0);
    for (size_t fi = 0; fi < m.faces.size(); ++fi) {
        const Face& f = m.faces[fi];
        volume[componentOf[fi]] += glm::dot(m.positions[f[0]], glm::cross(m.positions[f[1]], m.positions[f[2]]));
        for (int k = 0; k < 3; ++k) if (adj[edgeKey(f[k], f[(k + 1) % 3])][1] == ~0u) open[componentOf[fi]] = 1;
    }
    for (size_t fi = 0; fi < m.faces.size(); ++fi)
        if (!open[componentOf[fi]] && volume[componentOf[fi]] < 0) { std::swap(m.faces[fi][1], m.faces[fi][2]); ++r.flippedFaces; }
}

} // namespace

std::vector<std::vector<std::uint32_t>> boundaryLoops(const TriMesh& m) {
    std::unordered_map<std::uint64_t, int> directed;
    directed.reserve(m.faces.size() * 3);
    for (const auto& f : m.faces)
        for (int k = 0; k < 3; ++k) directed[directedKey(f[k], f[(k + 1) % 3])]++;
    // Boundary half-edge b->a exists where a->b has no twin; next along the loop by vertex.
    std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> nextOf;
    for (const auto& f : m.faces)
        for (int k = 0; k < 3; ++k) {
            const auto a = f[k], b = f[(k + 1) % 3];
            if (!directed.count(directedKey(b, a))) nextOf[b].push_back(a); // loop runs opposite to the faces
        }
    std::vector<std::vector<std::uint32_t>> loops;
    while (!nextOf.empty()) {
        auto it = nextOf.begin();
        const std::uint32_t s = it->first;
        std::vector<std::uint32_t> loop{s};
        std::uint32_t cur = s;
        while (true) {
            auto jt = nextOf.find(cur);
            if (jt == nextOf.end()) break;
            const std::uint32_t nx = jt->second.back();
            jt->second.pop_back();
            if (jt->second.empty()) nextOf.erase(jt);
            if (nx == s) break;
            loop.push_back(nx);
            cur = nx;
            if (loop.size() > m.positions.size()) break;
        }
        loops.push_back(std::move(loop));
    }
    return loops;
}

Result<RepairReport> repairMesh(TriMesh& m, const RepairSettings& s) {
    RepairReport r;
    r.inputVertices = m.positions.size();
    r.inputFaces = m.faces.size();

    r.weldedVertices = weld(m, s.weldTolerance);

    // Degenerate and duplicate faces.
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> seen; // sorted triple hash -> faces
    std::vector<Face> kept;
    kept.reserve(m.faces.size());
    seen.reserve(m.faces.size());
    for (const Face& f : m.faces) {
        if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) { ++r.degenerateFaces; continue; }
        const double area2 = glm::length(glm::cross(m.positions[f[1]] - m.positions[f[0]], m.positions[f[2]] - m.positions[f[0]]));
        if (!(0.5 * area2 > s.degenerateArea)) { ++r.degenerateFaces; continue; }
        Face sorted = f;
        std::sort(sorted.begin(), sorted.end());
        const std::uint64_t h = (std::uint64_t(sorted[0]) * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t(sorted[1]) * 0xC2B2AE3D27D4EB4Full) ^ sorted[2];
        auto& bucket = seen[h];
        bool dup = false;
        for (auto k : bucket) {
            Face o = kept[k];
            std::sort(o.begin(), o.end());
            dup |= o == sorted;
        }
        if (dup) { ++r.duplicateFaces; continue; }
        bucket.push_back(std::uint32_t(kept.size()));
        kept.push_back(f);
    }
    m.faces = std::move(kept);
    if (m.faces.empty()) return makeError("repair: every face is degenerate");
    compactVertices(m);

    splitNonManifold(m, r);

    std::vector<std::uint32_t> componentOf;
    orient(m, r, componentOf, r.componentsFound);

    // Floating components: bbox diagonal small relative to the whole model's.
    {
        std::vector<Box> boxes(r.componentsFound);
        for (size_t fi = 0; fi < m.faces.size(); ++fi)
            for (auto v : m.faces[fi]) boxes[componentOf[fi]].extend(m.positions[v]);
        const double D = bounds(m).diagonal();
        std::vector<size_t> faceCount(r.componentsFound, 0);
        for (auto c : componentOf) ++faceCount[c];
        const size_t largest = size_t(std::max_element(faceCount.begin(), faceCount.end()) - faceCount.begin());
        std::vector<char> drop(r.componentsFound, 0);
        for (size_t c = 0; c < r.componentsFound; ++c)
            if (c != largest && boxes[c].diagonal() < s.floaterFraction * D) { drop[c] = 1; ++r.floatingComponentsRemoved; }
        std::vector<Face> keep;
        keep.reserve(m.faces.size());
        for (size_t fi = 0; fi < m.faces.size(); ++fi) {
            if (drop[componentOf[fi]]) ++r.floatingFacesRemoved;
            else keep.push_back(m.faces[fi]);
        }
        m.faces = std::move(keep);
        compactVertices(m);
    }

    // Holes: a loop is filled with a fan around its centroid (a new vertex), which the remesher then
    // refines; Liepa 2003's minimum-area triangulation would be the better shape for large holes.
    {
        const double D = bounds(m).diagonal();
        auto loops = boundaryLoops(m);
        r.holesFound = loops.size();
        for (const auto& loop : loops) {
            double perimeter = 0;
            glm::dvec3 c(0.0);
            glm::vec4 col(0.0f);
            for (size_t i = 0; i < loop.size(); ++i) {
                perimeter += glm::length(m.positions[loop[i]] - m.positions[loop[(i + 1) % loop.size()]]);
                c += m.positions[loop[i]];
                if (m.hasColors()) col += m.colors[loop[i]];
            }
            if (loop.size() < 3 || loop.size() > s.maxHoleEdges || perimeter > s.maxHoleFraction * D) { ++r.holesLeftOpen; continue; }
            ++r.holesFilled;
            if (loop.size() == 3) {
                m.faces.push_back({loop[0], loop[1], loop[2]});
                ++r.holeFacesAdded;
                continue;
            }
            c /= double(loop.size());
            const auto ci = std::uint32_t(m.positions.size());
            m.positions.push_back(c);
            if (m.hasColors() || !m.colors.empty()) m.colors.push_back(col / float(loop.size()));
            for (size_t i = 0; i < loop.size(); ++i) {
                // The loop runs opposite to the adjacent faces, so (a, b, centre) agrees with them.
                m.faces.push_back({loop[i], loop[(i + 1) % loop.size()], ci});
                ++r.holeFacesAdded;
            }
        }
    }
    r.outputVertices = m.positions.size();
    r.outputFaces = m.faces.size();
    return r;
}

} // namespace vitrine::pipeline::master
