#include "halfedge_mesh.h"

#include <unordered_map>

namespace vitrine::pipeline::master::detail {

Result<HalfedgeMesh> HalfedgeMesh::build(const TriMesh& mesh) {
    HalfedgeMesh m;
    m.pos = mesh.positions;
    m.hasColor = mesh.hasColors();
    if (m.hasColor) m.color = mesh.colors;
    const size_t nv = mesh.positions.size();
    m.m_vOut.assign(nv, -1);
    std::unordered_map<std::uint64_t, int> he; // directed (a,b) -> half-edge a->b
    he.reserve(mesh.faces.size() * 3);
    m.m_fHe.resize(mesh.faces.size());
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
        int hs[3];
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = mesh.faces[f][k], b = mesh.faces[f][(k + 1) % 3];
            const std::uint64_t key = (std::uint64_t(a) << 32) | b, rkey = (std::uint64_t(b) << 32) | a;
            if (he.count(key)) return makeError("remesh: the mesh is not an oriented manifold (edge used twice in one direction)");
            auto it = he.find(rkey);
            int h;
            if (it != he.end()) {
                h = it->second ^ 1;
                if (m.m_heFace[h] != -1) return makeError("remesh: the mesh is not manifold");
            } else {
                h = m.newEdge();
                m.m_heTo[h] = int(b);
                m.m_heTo[h ^ 1] = int(a);
            }
            he[key] = h;
            m.m_heFace[h] = int(f);
            hs[k] = h;
        }
        for (int k = 0; k < 3; ++k) {
            m.m_heNext[hs[k]] = hs[(k + 1) % 3];
            m.m_vOut[mesh.faces[f][k]] = hs[k];
        }
        m.m_fHe[f] = hs[0];
    }
    // Boundary half-edges: link them into loops. b->a boundary, its next leaves a.
    std::vector<int> boundaryOut(nv, -1);
    for (int h = 0; h < int(m.m_heTo.size()); ++h)
        if (m.m_heFace[h] < 0) {
            const int v = m.m_heTo[h ^ 1];
            if (boundaryOut[v] >= 0) return makeError("remesh: a vertex lies on two boundary loops (non-manifold vertex)");
            boundaryOut[v] = h;
        }
    for (int h = 0; h < int(m.m_heTo.size()); ++h)
        if (m.m_heFace[h] < 0) m.m_heNext[h] = boundaryOut[m.m_heTo[h]];
    for (size_t v = 0; v < nv; ++v)
        if (boundaryOut[v] >= 0) m.m_vOut[v] = boundaryOut[v];
    // Every vertex must have a single fan: walking its outgoing ring must visit all its half-edges.
    std::vector<int> degree(nv, 0);
    for (int h = 0; h < int(m.m_heTo.size()); ++h) ++degree[m.m_heTo[h ^ 1]];
    for (size_t v = 0; v < nv; ++v) {
        if (m.m_vOut[v] < 0) continue;
        int n = 0;
        m.forOutgoing(int(v), [&](int) { ++n; });
        if (n != degree[v]) return makeError("remesh: non-manifold vertex " + std::to_string(v));
    }
    m.m_liveFaces = mesh.faces.size();
    m.edgeFeature.assign(m.edgeCount(), 0);
    m.vertexLock.assign(nv, 0);
    return m;
}

TriMesh HalfedgeMesh::toTriMesh(std::vector<int>* faceOrigin) const {
    if (faceOrigin) faceOrigin->clear();
    TriMesh t;
    std::vector<std::uint32_t> remap(pos.size(), ~0u);
    for (int v = 0; v < int(pos.size()); ++v)
        if (m_vOut[v] >= 0) {
            remap[v] = std::uint32_t(t.positions.size());
            t.positions.push_back(pos[v]);
            if (hasColor) t.colors.push_back(color[v]);
        }
    for (int f = 0; f < int(m_fHe.size()); ++f) {
        if (m_fHe[f] < 0) continue;
        const int h = m_fHe[f];
        t.faces.push_back({remap[from(h)], remap[to(h)], remap[to(next(h))]});
        if (faceOrigin) faceOrigin->push_back(f);
    }
    return t;
}

int HalfedgeMesh::valence(int v) const {
    int n = 0;
    forOutgoing(v, [&](int) { ++n; });
    return n;
}

int HalfedgeMesh::newEdge() {
    for (int k = 0; k < 2; ++k) {
        m_heTo.push_back(-1);
        m_heNext.push_back(-1);
        m_heFace.push_back(-1);
    }
    edgeFeature.push_back(0);
    return int(m_heTo.size()) - 2;
}

int HalfedgeMesh::prevBoundary(int h) const {
    // The half-edge entering from(h) whose next is h.
    int result = -1;
    forOutgoing(from(h), [&](int o) { if (m_heNext[o ^ 1] == h) result = o ^ 1; });
    return result;
}

void HalfedgeMesh::fixOutgoing(int v) {
    if (m_vOut[v] < 0) return;
    int best = m_vOut[v];
    forOutgoing(v, [&](int o) { if (m_heFace[o] < 0) best = o; });
    m_vOut[v] = best;
}

int HalfedgeMesh::splitEdge(int h0, const glm::dvec3& p) {
    const int h1 = h0 ^ 1;
    const int b = to(h0);
    const int prev1 = isBoundary(h1) ? prevBoundary(h1) : -1;
    const int m = int(pos.size());
    pos.push_back(p);
    if (hasColor) color.push_back(glm::vec4(1.0f));
    vertexLock.push_back(0);
    m_vOut.push_back(h1);
    const int e = newEdge(); // e: m->b, e^1: b->m
    edgeFeature[e >> 1] = edgeFeature[h0 >> 1];
    m_heTo[e] = b;
    m_heTo[e ^ 1] = m;
    m_heTo[h0] = m; // a->m; h1 is now m->a
    if (!isBoundary(h0)) {
        const int f0 = face(h0), n0 = next(h0), p0 = next(n0), c = to(n0);
        const int g = newEdge(); // g: m->c
        m_heTo[g] = c;
        m_heTo[g ^ 1] = m;
        const int f2 = int(m_fHe.size());
        m_fHe.push_back(e);
        ++m_liveFaces;
        m_heNext[h0] = g; m_heNext[g] = p0; m_heNext[p0] = h0;
        m_heFace[g] = f0; m_fHe[f0] = h0;
        m_heNext[e] = n0; m_heNext[n0] = g ^ 1; m_heNext[g ^ 1] = e;
        m_heFace[e] = m_heFace[n0] = m_heFace[g ^ 1] = f2;
    } else {
        m_heNext[e] = next(h0);
        m_heNext[h0] = e;
        m_heFace[e] = -1;
    }
    if (!isBoundary(h1)) {
        const int f1 = face(h1), n1 = next(h1), p1 = next(n1), d = to(n1);
        const int k = newEdge(); // k: d->m, k^1: m->d
        m_heTo[k] = m;
        m_heTo[k ^ 1] = d;
        const int f3 = int(m_fHe.size());
        m_fHe.push_back(e ^ 1);
        ++m_liveFaces;
        m_heNext[h1] = n1; m_heNext[n1] = k; m_heNext[k] = h1;
        m_heFace[k] = f1; m_fHe[f1] = h1;
        m_heNext[e ^ 1] = k ^ 1; m_heNext[k ^ 1] = p1; m_heNext[p1] = e ^ 1;
        m_heFace[e ^ 1] = m_heFace[k ^ 1] = m_heFace[p1] = f3;
    } else {
        m_heNext[prev1] = e ^ 1;
        m_heNext[e ^ 1] = h1;
        m_heFace[e ^ 1] = -1;
    }
    if (m_vOut[b] == h1) m_vOut[b] = e ^ 1;
    fixOutgoing(m);
    fixOutgoing(b);
    return m;
}

int HalfedgeMesh::splitFace(int f, const glm::dvec3& p) {
    // Face (a, b, c) with half-edges h0 a->b, h1 b->c, h2 c->a becomes (a, b, v), (b, c, v), (c, a, v).
    const int h0 = m_fHe[f], h1 = next(h0), h2 = next(h1);
    const int a = from(h0), b = to(h0), c = to(h1);
    const int v = int(pos.size());
    pos.push_back(p);
    if (hasColor) color.push_back(glm::vec4(1.0f));
    vertexLock.push_back(0);
    const int x = newEdge(), y = newEdge(), z = newEdge(); // x: v->a, y: v->b, z: v->c (^1: towards v)
    m_heTo[x] = a; m_heTo[x ^ 1] = v;
    m_heTo[y] = b; m_heTo[y ^ 1] = v;
    m_heTo[z] = c; m_heTo[z ^ 1] = v;
    m_vOut.push_back(x);
    const int f1 = int(m_fHe.size()), f2 = f1 + 1;
    m_fHe.push_back(h1);
    m_fHe.push_back(h2);
    m_liveFaces += 2;
    m_fHe[f] = h0;
    m_heNext[h0] = y ^ 1; m_heNext[y ^ 1] = x; m_heNext[x] = h0;
    m_heFace[h0] = m_heFace[y ^ 1] = m_heFace[x] = f;
    m_heNext[h1] = z ^ 1; m_heNext[z ^ 1] = y; m_heNext[y] = h1;
    m_heFace[h1] = m_heFace[z ^ 1] = m_heFace[y] = f1;
    m_heNext[h2] = x ^ 1; m_heNext[x ^ 1] = z; m_heNext[z] = h2;
    m_heFace[h2] = m_heFace[x ^ 1] = m_heFace[z] = f2;
    return v;
}

bool HalfedgeMesh::collapseOk(int h) const {
    const int o = h ^ 1, a = from(h), b = to(h);
    if (m_heTo[h] < 0 || a == b) return false;
    // Boundary rules: an interior edge between two boundary vertices would pinch the surface.
    const bool edgeBoundary = isBoundary(h) || isBoundary(o);
    if (!edgeBoundary && isBoundaryVertex(a) && isBoundaryVertex(b)) return false;
    // Link condition: the common neighbours of a and b are exactly the apexes of the edge's faces.
    int apexes = 0, common = 0;
    int c = -1, d = -1;
    if (!isBoundary(h)) { c = to(next(h)); ++apexes; }
    if (!isBoundary(o)) { d = to(next(o)); ++apexes; }
    std::vector<int> na;
    na.reserve(8);
    forOutgoing(a, [&](int x) { na.push_back(to(x)); });
    forOutgoing(b, [&](int x) {
        const int w = to(x);
        for (int u : na) if (u == w) ++common;
    });
    if (common != apexes) return false;
    // A face whose other two edges are boundary would become an isolated edge.
    if (!isBoundary(h) && isBoundary(next(h) ^ 1) && isBoundary(next(next(h)) ^ 1)) return false;
    if (!isBoundary(o) && isBoundary(next(o) ^ 1) && isBoundary(next(next(o)) ^ 1)) return false;
    // Apexes of valence 3 would become valence 2 (a fold).
    if (c >= 0 && valence(c) <= 3 && !isBoundaryVertex(c)) return false;
    if (d >= 0 && valence(d) <= 3 && !isBoundaryVertex(d)) return false;
    if (m_liveFaces <= 4) return false;
    return true;
}

void HalfedgeMesh::collapse(int h) {
    const int o = h ^ 1, a = from(h), b = to(h);
    const bool fh = !isBoundary(h), fo = !isBoundary(o);
    const int hn = next(h), hp = fh ? next(hn) : prevBoundary(h);
    const int on = next(o), op = fo ? next(on) : prevBoundary(o);
    // Redirect every half-edge entering a to b.
    forOutgoing(a, [&](int x) { m_heTo[x ^ 1] = b; });
    // Unlink h and o from their loops.
    m_heNext[hp] = hn;
    m_heNext[op] = on;
    if (m_vOut[b] == o) m_vOut[b] = hn;
    m_vOut[a] = -2;
    m_heTo[h] = m_heTo[o] = -1;
    // Remove the faces that are now two-edge loops (hn -> hp and on -> op), merging their edges.
    auto collapseLoop = [&](int h0) {
        const int h1 = next(h0);               // the loop h0 -> h1 -> h0
        const int o0 = h0 ^ 1;                 // h0's twin; h1 takes its place
        const int v0 = from(h0), v1 = to(h0);
        const int f = face(h0), fOther = face(o0);
        const int prevO0 = fOther >= 0 ? next(next(o0)) : prevBoundary(o0);
        m_heNext[h1] = next(o0);
        m_heNext[prevO0] = h1;
        m_heFace[h1] = fOther;
        if (fOther >= 0 && m_fHe[fOther] == o0) m_fHe[fOther] = h1;
        if (m_vOut[v1] == o0) m_vOut[v1] = h1;
        if (m_vOut[v0] == h0) m_vOut[v0] = h1 ^ 1;
        edgeFeature[h1 >> 1] |= edgeFeature[h0 >> 1];
        m_heTo[h0] = m_heTo[o0] = -1;
        m_fHe[f] = -1;
        --m_liveFaces;
        fixOutgoing(v0);
        fixOutgoing(v1);
    };
    if (fh) collapseLoop(hn);
    if (fo) collapseLoop(on);
    fixOutgoing(b);
}

bool HalfedgeMesh::flipOk(int e) const {
    const int h = 2 * e, o = h + 1;
    if (m_heTo[h] < 0 || isBoundary(h) || isBoundary(o) || edgeFeature[e]) return false;
    const int a = from(h), b = to(h), c = to(next(h)), d = to(next(o));
    if (c == d || valence(a) <= 3 || valence(b) <= 3) return false;
    bool exists = false;
    forOutgoing(c, [&](int x) { exists |= to(x) == d; });
    return !exists;
}

void HalfedgeMesh::flip(int e) {
    const int h = 2 * e, o = h + 1;
    const int a = from(h), b = to(h);
    const int hn = next(h), hp = next(hn), on = next(o), op = next(on);
    const int c = to(hn), d = to(on);
    const int f0 = face(h), f1 = face(o);
    // f0 = (c->d, d->b, b->c), f1 = (d->c, c->a, a->d).
    m_heTo[h] = d;
    m_heTo[o] = c;
    m_heNext[h] = op; m_heNext[op] = hn; m_heNext[hn] = h;
    m_heNext[o] = hp; m_heNext[hp] = on; m_heNext[on] = o;
    m_heFace[op] = f0;
    m_heFace[hp] = f1;
    m_fHe[f0] = h;
    m_fHe[f1] = o;
    if (m_vOut[a] == h) m_vOut[a] = on;
    if (m_vOut[b] == o) m_vOut[b] = hn;
}

} // namespace vitrine::pipeline::master::detail
