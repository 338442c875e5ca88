// Quad-dominant remeshing driver (quad_remesh.h): input checks, density, features, the hierarchy and
// fields (hierarchy.h), extraction (extract.h), hole filling and projection onto the input.
#include "vitrine/pipeline/quad/quad_remesh.h"

#include "extract.h"
#include "hierarchy.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/morton.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <queue>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace vitrine::pipeline::quad {

size_t QuadMesh::quadCount() const {
    return size_t(std::count_if(faces.begin(), faces.end(), [](const auto& f) { return f[3] != kNoVertex; }));
}

namespace {

using detail::Constraint;
using detail::Level;
using master::TriMesh;

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) { return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

// Splits every edge longer than maxEdge at its midpoint (red-green refinement: a face with one,
// two or three split edges becomes two, three or four triangles; the midpoint is shared by both faces
// of the edge, so the mesh stays conforming), until none is longer or the face count would pass
// maxFaces. The surface is unchanged, only denser where it was coarse: the position field needs input
// edges shorter than the lattice spacing, or edges would skip lattice points (IM15 §6 assumes it too).
TriMesh refine(const TriMesh& input, double maxEdge, size_t maxFaces) {
    TriMesh m = input;
    m.colors.clear();
    for (int round = 0; round < 12; ++round) {
        std::unordered_map<std::uint64_t, std::uint32_t> mid;
        for (const auto& f : m.faces)
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t a = f[k], b = f[(k + 1) % 3];
                if (glm::length(m.positions[a] - m.positions[b]) > maxEdge) mid.try_emplace(edgeKey(a, b), kNoVertex);
            }
        if (mid.empty() || m.faces.size() + 3 * mid.size() > maxFaces) break;
        for (auto& [key, v] : mid) {
            v = std::uint32_t(m.positions.size());
            m.positions.push_back(0.5 * (m.positions[key >> 32] + m.positions[key & 0xffffffffu]));
        }
        std::vector<std::array<std::uint32_t, 3>> out;
        out.reserve(m.faces.size() + 3 * mid.size());
        for (const auto& f : m.faces) {
            std::uint32_t c[3];
            int marked = 0, first = -1;
            for (int k = 0; k < 3; ++k) {
                auto it = mid.find(edgeKey(f[k], f[(k + 1) % 3]));
                c[k] = it == mid.end() ? kNoVertex : it->second;
                if (c[k] != kNoVertex) ++marked, first = first < 0 ? k : first;
            }
            if (marked == 0) {
                out.push_back(f);
            } else if (marked == 3) {
                out.push_back({f[0], c[0], c[2]}), out.push_back({f[1], c[1], c[0]}), out.push_back({f[2], c[2], c[1]});
                out.push_back({c[0], c[1], c[2]});
            } else if (marked == 1) {
                const int k = first; // edge (f[k], f[k+1]) split
                out.push_back({f[k], c[k], f[(k + 2) % 3]}), out.push_back({c[k], f[(k + 1) % 3], f[(k + 2) % 3]});
            } else {
                int k = 0; // the unsplit edge is (f[k+2], f[k]); edges k and k+1 are split
                while (c[k] == kNoVertex || c[(k + 1) % 3] == kNoVertex) ++k;
                const std::uint32_t a = f[k], b = f[(k + 1) % 3], d = f[(k + 2) % 3], mab = c[k], mbd = c[(k + 1) % 3];
                out.push_back({mab, b, mbd});
                // The quad (a, mab, mbd, d) along its shorter diagonal.
                if (glm::length(m.positions[a] - m.positions[mbd]) <= glm::length(m.positions[mab] - m.positions[d]))
                    out.push_back({a, mab, mbd}), out.push_back({a, mbd, d});
                else
                    out.push_back({a, mab, d}), out.push_back({mab, mbd, d});
            }
        }
        m.faces = std::move(out);
    }
    return m;
}

// Renumbers the vertices along a Morton (Z-order) curve of their positions. The field sweeps read
// every vertex's neighbours; in a scan's own order (or a subdivision's, midpoints appended) they are
// scattered through memory and each read misses the cache (the hottest instruction of the position
// sweep on the 1.1M-triangle bench was such a load). Coarse levels keep the order (hierarchy.cpp).
void renumberAlongMorton(TriMesh& m) {
    const std::vector<std::uint32_t> order = master::mortonOrder(m.positions);
    std::vector<std::uint32_t> newIndex(order.size());
    std::vector<glm::dvec3> pos(order.size());
    for (size_t k = 0; k < order.size(); ++k) newIndex[order[k]] = std::uint32_t(k), pos[k] = m.positions[order[k]];
    m.positions.swap(pos);
    for (auto& f : m.faces)
        for (auto& v : f) v = newIndex[v];
}

struct Features {
    std::vector<std::uint8_t> boundary;
    size_t feature = 0, corner = 0, boundaryCount = 0;
};

// Level 0 from the (possibly subdivided) input: positions, area-weighted normals, dual areas, the
// vertex graph, and the constraints of sharp and boundary edges (quad_remesh.h, step 2).
Features buildLevel0(const TriMesh& m, double featureAngleDeg, double minFeatureLength, Level& l) {
    const size_t n = m.positions.size(), nf = m.faces.size();
    l.p = m.positions;
    l.n.assign(n, glm::dvec3(0.0));
    l.area.assign(n, 0.0);
    std::vector<glm::dvec3> fn(nf);
    for (size_t f = 0; f < nf; ++f) {
        const auto& t = m.faces[f];
        const glm::dvec3 c = glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
        const double a2 = glm::length(c);
        fn[f] = a2 > 0 ? c / a2 : glm::dvec3(0.0);
        for (int k = 0; k < 3; ++k) l.n[t[k]] += c, l.area[t[k]] += a2 / 6.0;
    }
    for (size_t i = 0; i < n; ++i) {
        const double len = glm::length(l.n[i]);
        l.n[i] = len > 0 ? l.n[i] / len : glm::dvec3(0, 0, 1);
    }
    // Edges with their faces: (key, face) sorted by key.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> ef;
    ef.reserve(nf * 3);
    for (std::uint32_t f = 0; f < nf; ++f)
        for (int k = 0; k < 3; ++k) ef.push_back({edgeKey(m.faces[f][k], m.faces[f][(k + 1) % 3]), f});
    tbb::parallel_sort(ef.begin(), ef.end());
    const double cosFeature = std::cos(featureAngleDeg * 3.14159265358979323846 / 180.0);
    std::vector<std::vector<std::uint32_t>> featureNb(n), sharpNb(n); // boundary + kept sharp edges; sharp edges
    std::vector<std::uint64_t> edges;
    edges.reserve(ef.size() / 2 + 16);
    Features feat;
    feat.boundary.assign(n, 0);
    for (size_t s = 0; s < ef.size();) {
        size_t e = s;
        while (e < ef.size() && ef[e].first == ef[s].first) ++e;
        const std::uint32_t a = std::uint32_t(ef[s].first >> 32), b = std::uint32_t(ef[s].first & 0xffffffffu);
        edges.push_back(ef[s].first);
        bool feature = false;
        if (e - s == 1) feature = true, feat.boundary[a] = feat.boundary[b] = 1;
        else if (e - s == 2) feature = glm::dot(fn[ef[s].second], fn[ef[s + 1].second]) < cosFeature;
        if (feature && e - s == 1) featureNb[a].push_back(b), featureNb[b].push_back(a);
        else if (feature) sharpNb[a].push_back(b), sharpNb[b].push_back(a);
        s = e;
    }
    // Sharp edges count only in connected chains at least minFeatureLength long (default 2 h): a scan's noise,
    // or a master remesh's odd fold, leaves isolated edges above the feature angle, each of which
    // would pin a corner of the lattice (the bumpy test sphere: 1,686 corners and 57 % quads at 600
    // faces; with the short chains dropped 85 %, as without any features). A crease shorter than
    // the lattice spacing cannot be a lattice line anyway.
    {
        std::vector<std::uint32_t> comp(n, kNoVertex), stack;
        std::vector<double> length;
        for (std::uint32_t s0 = 0; s0 < n; ++s0) {
            if (sharpNb[s0].empty() || comp[s0] != kNoVertex) continue;
            const std::uint32_t c = std::uint32_t(length.size());
            length.push_back(0);
            comp[s0] = c, stack.push_back(s0);
            while (!stack.empty()) {
                const std::uint32_t v = stack.back();
                stack.pop_back();
                for (std::uint32_t w : sharpNb[v]) {
                    if (v < w) length[c] += glm::length(m.positions[w] - m.positions[v]);
                    if (comp[w] == kNoVertex) comp[w] = c, stack.push_back(w);
                }
            }
        }
        for (std::uint32_t v = 0; v < n; ++v)
            if (!sharpNb[v].empty() && length[comp[v]] >= minFeatureLength)
                featureNb[v].insert(featureNb[v].end(), sharpNb[v].begin(), sharpNb[v].end());
    }
    // CSR graph.
    l.adjStart.assign(n + 1, 0);
    for (std::uint64_t k : edges) ++l.adjStart[(k >> 32) + 1], ++l.adjStart[(k & 0xffffffffu) + 1];
    for (size_t i = 0; i < n; ++i) l.adjStart[i + 1] += l.adjStart[i];
    l.adj.resize(l.adjStart[n]);
    std::vector<std::uint32_t> fill(l.adjStart.begin(), l.adjStart.end() - 1);
    for (std::uint64_t k : edges) {
        const std::uint32_t a = std::uint32_t(k >> 32), b = std::uint32_t(k & 0xffffffffu);
        l.adj[fill[a]++] = b, l.adj[fill[b]++] = a;
    }
    // Constraints: two feature edges in (nearly) one line -> a line; one, or three and more -> a point.
    l.kind.assign(n, Constraint::None);
    l.cPoint = l.p;
    l.cDir.assign(n, glm::dvec3(0.0));
    for (size_t i = 0; i < n; ++i) {
        const auto& f = featureNb[i];
        if (f.empty()) continue;
        if (feat.boundary[i]) ++feat.boundaryCount;
        if (f.size() == 2) {
            const glm::dvec3 d0 = glm::normalize(m.positions[f[0]] - m.positions[i]), d1 = glm::normalize(m.positions[f[1]] - m.positions[i]);
            if (glm::dot(d0, d1) < -0.866) { // within 30 degrees of straight
                l.kind[i] = Constraint::Line, l.cDir[i] = glm::normalize(d0 - d1), ++feat.feature;
                continue;
            }
        }
        l.kind[i] = Constraint::Point, ++feat.corner;
        if (f.size() == 1) l.cDir[i] = glm::normalize(m.positions[f[0]] - m.positions[i]);
    }
    return feat;
}

// Fills a cycle of 5+ vertices (a hole of the extracted graph). A small one (all diagonals under
// 2.5 h) is cut into quads (and one triangle when odd) along the shortest diagonal that is not already
// an edge (which would make it non-manifold). A larger one gets a centre vertex (`centre`, the caller
// projects it onto the surface) joined to every other boundary vertex: quads around it, one triangle
// when odd, so the fill follows the surface instead of spanning it.
void fillPolygon(std::vector<std::uint32_t> poly, std::vector<glm::dvec3>& pos, std::unordered_set<std::uint64_t>& edges, double h,
                 std::vector<std::array<std::uint32_t, 4>>& out) {
    double widest = 0;
    glm::dvec3 centre(0.0);
    for (size_t i = 0; i < poly.size(); ++i) {
        centre += pos[poly[i]] / double(poly.size());
        for (size_t j = i + 1; j < poly.size(); ++j) widest = std::max(widest, glm::length(pos[poly[i]] - pos[poly[j]]));
    }
    if (widest > 2.5 * h) {
        const std::uint32_t c = std::uint32_t(pos.size());
        pos.push_back(centre);
        const size_t n = poly.size();
        if (n % 2) out.push_back({c, poly[n - 1], poly[0], kNoVertex});
        for (size_t i = 0; i + 2 <= n - (n % 2); i += 2) out.push_back({c, poly[i], poly[i + 1], poly[(i + 2) % n]});
        return;
    }
    while (poly.size() > 4) {
        const size_t n = poly.size();
        const size_t span = n % 2 ? 2 : 3; // a triangle (i, i+1, i+2) or a quad (i .. i+3)
        size_t best = n;
        double bestLen = 1e300;
        for (size_t i = 0; i < n; ++i) {
            const std::uint32_t a = poly[i], b = poly[(i + span) % n];
            if (a == b || edges.count(edgeKey(a, b))) continue;
            const double len = glm::length(pos[a] - pos[b]);
            if (len < bestLen) bestLen = len, best = i;
        }
        if (best == n) best = 0; // every diagonal exists already: cut anyway (the caller's checks report it)
        std::array<std::uint32_t, 4> f{poly[best], poly[(best + 1) % n], poly[(best + 2) % n], kNoVertex};
        if (span == 3) f[3] = poly[(best + 3) % n];
        out.push_back(f);
        edges.insert(edgeKey(poly[best], poly[(best + span) % n]));
        // Remove the cut-off interior vertices (best + 1 .. best + span - 1).
        std::vector<std::uint32_t> rest;
        for (size_t k = 0; k < n; ++k) {
            const size_t rel = (k + n - best) % n;
            if (rel == 0 || rel >= span) rest.push_back(poly[k]);
        }
        poly.swap(rest);
    }
    out.push_back({poly[0], poly[1], poly[2], poly.size() == 4 ? poly[3] : kNoVertex});
}

// A vertex whose faces form more than one fan (two cones touching at a point, which the split of a
// self-touching cycle can leave) gets one copy per extra fan, so every vertex is manifold. Faces are
// quads or triangles over `count` vertices; returns the number of copies made.
size_t splitPinchedVertices(std::vector<std::array<std::uint32_t, 4>>& faces, std::vector<glm::dvec3>& pos) {
    const size_t n = pos.size();
    std::vector<std::uint32_t> start(n + 1, 0);
    for (const auto& f : faces)
        for (int k = 0; k < (f[3] == kNoVertex ? 3 : 4); ++k) ++start[f[k] + 1];
    for (size_t v = 0; v < n; ++v) start[v + 1] += start[v];
    std::vector<std::uint32_t> corner(start[n]), fill(start.begin(), start.end() - 1); // face * 4 + k
    for (std::uint32_t fi = 0; fi < faces.size(); ++fi)
        for (int k = 0; k < (faces[fi][3] == kNoVertex ? 3 : 4); ++k) corner[fill[faces[fi][k]]++] = fi * 4 + std::uint32_t(k);
    size_t copies = 0;
    std::vector<std::uint32_t> comp;
    for (size_t v = 0; v < n; ++v) {
        const std::uint32_t b = start[v], e = start[v + 1];
        if (e - b < 2) continue;
        // Union the corners at v whose faces share an edge at v (the same neighbour before or after v).
        comp.resize(e - b);
        for (std::uint32_t i = 0; i < e - b; ++i) comp[i] = i;
        auto find = [&](std::uint32_t x) { while (comp[x] != x) x = comp[x] = comp[comp[x]]; return x; };
        auto around = [&](std::uint32_t c, int dir) {
            const auto& f = faces[c / 4];
            const int m = f[3] == kNoVertex ? 3 : 4;
            return f[(int(c % 4) + m + dir) % m];
        };
        for (std::uint32_t i = 0; i < e - b; ++i)
            for (std::uint32_t j = i + 1; j < e - b; ++j)
                if (around(corner[b + i], 1) == around(corner[b + j], -1) || around(corner[b + i], -1) == around(corner[b + j], 1))
                    comp[find(i)] = find(j);
        std::unordered_map<std::uint32_t, std::uint32_t> copyOf; // component root -> vertex
        const std::uint32_t keep = find(0);
        for (std::uint32_t i = 0; i < e - b; ++i) {
            const std::uint32_t r = find(i);
            if (r == keep) continue;
            auto [it, fresh] = copyOf.try_emplace(r, std::uint32_t(pos.size()));
            if (fresh) pos.push_back(pos[v]), ++copies;
            faces[corner[b + i] / 4][corner[b + i] % 4] = it->second;
        }
    }
    return copies;
}

// Principal curvature directions per vertex and the confidence in them, as the weight of the
// curvature term in the orientation smoothing (field.cpp).
//  1. Shape operator per vertex, fitted by least squares to the normal differences along the one-ring
//     (S e_ij ~ n_j - n_i in the tangent plane; Rusinkiewicz 2004 §3 uses the same relation per face),
//     kept as a 3D tensor a uu^T + b (uw^T + wu^T) + c ww^T.
//  2. The tensors are averaged over neighbourhoods of radius ~h (area-weighted Jacobi sweeps, a
//     diffusion: (h / mean edge)^2 / 2 of them, at most 24), so curvature and noise below the
//     lattice's scale do not show, then projected back onto each tangent plane (Rusinkiewicz 2004 §4 re-expresses tensors
//     the same way).
//  3. Confidence = anisotropy |k1 - k2| / (|k1| + |k2| + 0.1 / h): 0 on umbilic points (a sphere) and
//     on flat parts (curvature radius >> 10 h), near 1 on a cylinder or a saddle. Measured with a larger
//     term: 0.3-0.5 / h flips 3-6 torus triangles at singularities, 1 / h leaves the torus 68.6 % aligned.
//  4. Fade near constraints: 0 within 8 h of a boundary or sharp-feature vertex (graph distance),
//     ramping to 1 at 12 h. The smoothing is stiff only at short wavelengths, so even a weak curvature
//     pull turns the field over a whole region against the hard boundary alignment (the open wavy grid,
//     saddles at 45 degrees to its border: 87.6 % quads and 1.47 % Hausdorff with a 3 h fade, 98.5 % /
//     0.12 % with weights below 0.02; docs/quad.md). Constraints win where both are present.
// weight = min(2, scale x confidence x fade); scale <= 0 turns the term off.
void principalDirections(Level& l, double h, double scale) {
    const size_t n = l.size();
    l.kDir.clear(), l.kWeight.clear();
    if (scale <= 0 || n == 0) return; // off: no curvature term on any level
    auto basis = [&](size_t i, glm::dvec3& u, glm::dvec3& w) {
        const glm::dvec3 nn = l.n[i];
        u = std::abs(nn.x) < 0.9 ? glm::normalize(glm::cross(nn, glm::dvec3(1, 0, 0))) : glm::normalize(glm::cross(nn, glm::dvec3(0, 1, 0)));
        w = glm::cross(nn, u);
    };
    std::vector<glm::dmat3> T(n, glm::dmat3(0.0));
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
        glm::dvec3 u, w;
        basis(i, u, w);
        const glm::dvec3 nn = l.n[i];
        // Unknowns (a, b, c) of S = [[a, b], [b, c]]: rows (ex, ey, 0) . = dnx and (0, ex, ey) . = dny.
        double A[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, r[3] = {0, 0, 0};
        for (std::uint32_t k = l.adjStart[i]; k < l.adjStart[i + 1]; ++k) {
            const std::uint32_t j = l.adj[k];
            const glm::dvec3 e = l.p[j] - l.p[i], dn = l.n[j] - nn;
            const double ex = glm::dot(e, u), ey = glm::dot(e, w), nx = glm::dot(dn, u), ny = glm::dot(dn, w);
            const double r1[3] = {ex, ey, 0}, r2[3] = {0, ex, ey};
            for (int a = 0; a < 3; ++a) {
                for (int b = 0; b < 3; ++b) A[a][b] += r1[a] * r1[b] + r2[a] * r2[b];
                r[a] += r1[a] * nx + r2[a] * ny;
            }
        }
        // Cramer's rule on the 3x3 normal equations.
        auto det3 = [](double M[3][3]) {
            return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                   M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
        };
        const double d = det3(A);
        if (!(std::abs(d) > 1e-30)) return;
        double x[3];
        for (int c = 0; c < 3; ++c) {
            double M[3][3];
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) M[a][b] = b == c ? r[a] : A[a][b];
            x[c] = det3(M) / d;
        }
        if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2])) return;
        T[i] = x[0] * glm::outerProduct(u, u) + x[1] * (glm::outerProduct(u, w) + glm::outerProduct(w, u)) + x[2] * glm::outerProduct(w, w);
    });
    // 2. Averaging over ~h: one sweep per graph ring inside h.
    double edgeSum = 0;
    for (size_t i = 0; i < n; ++i)
        for (std::uint32_t k = l.adjStart[i]; k < l.adjStart[i + 1]; ++k) edgeSum += glm::length(l.p[l.adj[k]] - l.p[i]);
    const double meanEdge = l.adj.empty() ? h : edgeSum / double(l.adj.size());
    const double rings = h / std::max(meanEdge, 1e-12);
    const int sweeps = std::clamp(int(std::ceil(0.5 * rings * rings)), 1, 24); // diffusion: radius ~ sqrt(2 sweeps) rings
    std::vector<glm::dmat3> next(n);
    for (int it = 0; it < sweeps; ++it) {
        tbb::parallel_for(size_t(0), n, [&](size_t i) {
            glm::dmat3 s = T[i] * l.area[i];
            double wsum = l.area[i];
            for (std::uint32_t k = l.adjStart[i]; k < l.adjStart[i + 1]; ++k) s += T[l.adj[k]] * l.area[l.adj[k]], wsum += l.area[l.adj[k]];
            next[i] = wsum > 0 ? s / wsum : T[i];
        });
        T.swap(next);
    }
    // 4. Graph distance to the nearest constrained vertex, up to 12 h (Dijkstra from all of them).
    const double fadeStart = 8.0 * h, fadeDist = 12.0 * h;
    std::vector<double> dist(n, fadeDist);
    {
        using Item = std::pair<double, std::uint32_t>;
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
        for (std::uint32_t i = 0; i < n; ++i)
            if (l.kind[i] != Constraint::None) dist[i] = 0, pq.push({0.0, i});
        while (!pq.empty()) {
            const auto [d, i] = pq.top();
            pq.pop();
            if (d > dist[i]) continue;
            for (std::uint32_t k = l.adjStart[i]; k < l.adjStart[i + 1]; ++k) {
                const std::uint32_t j = l.adj[k];
                const double dj = d + glm::length(l.p[j] - l.p[i]);
                if (dj < dist[j]) dist[j] = dj, pq.push({dj, j});
            }
        }
    }
    // 3. Directions and weights.
    l.kDir.assign(n, glm::dvec3(0.0));
    l.kWeight.assign(n, 0.0);
    const double eps = 0.1 / h;
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
        glm::dvec3 u, w;
        basis(i, u, w);
        const double a = glm::dot(u, T[i] * u), b = glm::dot(u, T[i] * w), c = glm::dot(w, T[i] * w);
        const double half = 0.5 * (a - c), root = std::sqrt(half * half + b * b); // k1 - k2 = 2 root
        const double mean = 0.5 * (a + c), k1 = mean + root, k2 = mean - root;
        const double confidence = 2 * root / (std::abs(k1) + std::abs(k2) + eps);
        const double theta = 0.5 * std::atan2(2 * b, a - c); // eigenvector of k1
        l.kDir[i] = u * std::cos(theta) + w * std::sin(theta);
        const double fade = std::clamp((dist[i] - fadeStart) / (fadeDist - fadeStart), 0.0, 1.0);
        const double weight = std::min(2.0, scale * confidence * fade);
        l.kWeight[i] = std::isfinite(weight) ? weight : 0.0;
    });
}

} // namespace

Result<QuadMesh> quadRemesh(const TriMesh& input, const QuadRemeshSettings& s, QuadRemeshReport* report, const ProgressFn& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    if (input.faces.empty()) return makeError("quad remesh: the input has no triangles");
    for (const auto& p : input.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return makeError("quad remesh: non-finite vertex coordinate");
    for (const auto& f : input.faces)
        for (auto v : f)
            if (v >= input.positions.size()) return makeError("quad remesh: face index " + std::to_string(v) + " out of range");
    if (s.targetEdgeLength <= 0 && s.targetFaces < 4) return makeError("quad remesh: the face budget must be at least 4");
    const double area = master::surfaceArea(input);
    if (!(area > 0)) return makeError("quad remesh: the input has zero area");
    double h = s.targetEdgeLength > 0 ? s.targetEdgeLength : std::sqrt(area / double(s.targetFaces));

    // The projection's search tree is built alongside the fields (a serial build: it takes a core
    // the hierarchy's serial parts leave idle; 0.65 s of the 1.1M-triangle bench).
    std::optional<master::AabbTree> treeSlot;
    tbb::task_group treeTask;
    treeTask.run([&] { treeSlot.emplace(input); });
    QuadRemeshReport rep;
    rep.inputVertices = input.positions.size(), rep.inputTriangles = input.faces.size();
    // Density (IM15 §6): uniform 1-to-4 subdivision while the mean edge is longer than h / 2, then the
    // few edges still longer than h (e.g. a flat hole fill of the scan) are split, within a memory bound.
    TriMesh work = input;
    work.colors.clear();
    for (double edge = master::meanEdgeLength(input); edge > 0.5 * h && work.faces.size() * 4 <= (size_t(1) << 23); edge *= 0.5)
        work = master::subdivideMidpoints(work);
    work = refine(work, h, size_t(1) << 23);
    renumberAlongMorton(work);
    const TriMesh* fine = &work;
    if (progress) progress("quad", 0.02);
    std::vector<Level> levels(1);
    const Features feat = buildLevel0(*fine, s.featureAngleDeg, s.minFeatureChain * h, levels[0]);
    rep.featureVertices = feat.feature, rep.cornerVertices = feat.corner, rep.boundaryVertices = feat.boundaryCount;
    principalDirections(levels[0], h, s.curvatureWeight);
    auto t = std::chrono::steady_clock::now();
    detail::buildHierarchy(levels);
    rep.levels = levels.size();
    rep.hierarchySeconds = seconds(t);
    if (progress) progress("quad", 0.1);
    t = std::chrono::steady_clock::now();
    detail::solveOrientation(levels, h, s.orientationIterations, s.fineIterations);
    rep.orientationSeconds = seconds(t);
    if (progress) progress("quad", 0.3);

    treeTask.wait();
    const master::AabbTree& tree = *treeSlot;
    QuadMesh out;
    for (int pass = 0; pass < 2; ++pass) {
        t = std::chrono::steady_clock::now();
        detail::solvePosition(levels, h, s.positionIterations, s.fineIterations);
        rep.positionSeconds += seconds(t);
        if (progress) progress("quad", pass == 0 ? 0.5 : 0.8);
        t = std::chrono::steady_clock::now();
        detail::ExtractedGraph g = detail::extractGraph(levels[0], h, feat.boundary);
        // Faces: triangles and quads kept; longer cycles are holes: along the input's boundary (3/4 of
        // their vertices on it) or too long, they stay open, else they are filled.
        std::unordered_set<std::uint64_t> edges;
        for (const auto& f : g.faces)
            for (size_t k = 0; k < f.size(); ++k) edges.insert(edgeKey(f[k], f[(k + 1) % f.size()]));
        QuadMesh q;
        size_t split = 0, open = 0;
        for (const auto& f : g.faces) {
            if (f.size() <= 4) {
                q.faces.push_back({f[0], f[1], f[2], f.size() == 4 ? f[3] : kNoVertex});
                continue;
            }
            size_t onBoundary = 0;
            for (auto v : f) onBoundary += g.boundary[v];
            if (f.size() > s.maxHoleEdges || 4 * onBoundary >= 3 * f.size()) {
                ++open;
                continue;
            }
            fillPolygon(f, g.positions, edges, h, q.faces);
            ++split;
        }
        const size_t pinched = splitPinchedVertices(q.faces, g.positions);
        // Compact and project onto the input surface.
        std::vector<std::uint32_t> remap(g.positions.size(), kNoVertex);
        for (auto& f : q.faces)
            for (auto& v : f) {
                if (v == kNoVertex) continue;
                if (remap[v] == kNoVertex) remap[v] = std::uint32_t(q.positions.size()), q.positions.push_back(g.positions[v]);
                v = remap[v];
            }
        if (input.hasColors()) q.colors.resize(q.positions.size());
        tbb::parallel_for(size_t(0), q.positions.size(), [&](size_t i) {
            const auto cp = tree.closest(q.positions[i]);
            q.positions[i] = cp.point;
            if (input.hasColors()) q.colors[i] = tree.colorAt(cp);
        });
        rep.extractionSeconds += seconds(t);
        rep.passes = pass + 1;
        rep.pinchedVertices = pinched, rep.polygonsSplit = split, rep.holesLeftOpen = open, rep.removedVertices = g.removedVertices;
        rep.edgeLength = h;
        out = std::move(q);
        if (s.targetEdgeLength > 0 || out.faces.empty()) break;
        const double ratio = double(out.faces.size()) / double(s.targetFaces);
        if (std::abs(ratio - 1.0) <= s.budgetTolerance) break;
        h *= std::sqrt(ratio);
    }
    if (out.faces.empty()) return makeError("quad remesh: no faces could be extracted (target edge length " + std::to_string(h) + " mm)");
    rep.quads = out.quadCount(), rep.triangles = out.faces.size() - rep.quads;
    rep.seconds = seconds(t0);
    if (progress) progress("quad", 1.0);
    if (report) *report = rep;
    return out;
}

TriMesh triangulate(const QuadMesh& m) {
    TriMesh t;
    t.positions = m.positions;
    t.colors = m.colors;
    std::unordered_set<std::uint64_t> edges;
    for (const auto& f : m.faces) {
        const int k = f[3] == kNoVertex ? 3 : 4;
        for (int i = 0; i < k; ++i) edges.insert(edgeKey(f[i], f[(i + 1) % k]));
    }
    t.faces.reserve(m.faces.size() * 2);
    for (const auto& f : m.faces) {
        if (f[3] == kNoVertex) {
            t.faces.push_back({f[0], f[1], f[2]});
            continue;
        }
        // Adaptive: a diagonal whose two triangles both face the quad's normal (the cross product of
        // its diagonals) beats one that folds the quad; then the shorter one; never one that is
        // already an edge elsewhere.
        const glm::dvec3 *p0 = &m.positions[f[0]], *p1 = &m.positions[f[1]], *p2 = &m.positions[f[2]], *p3 = &m.positions[f[3]];
        const glm::dvec3 nq = glm::cross(*p2 - *p0, *p3 - *p1);
        auto faces = [&](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) { return glm::dot(glm::cross(b - a, c - a), nq) > 0; };
        const bool ok02 = faces(*p0, *p1, *p2) && faces(*p0, *p2, *p3), ok13 = faces(*p1, *p2, *p3) && faces(*p1, *p3, *p0);
        bool use02 = ok02 != ok13 ? ok02 : glm::length(*p0 - *p2) <= glm::length(*p1 - *p3);
        if (use02 && edges.count(edgeKey(f[0], f[2]))) use02 = false;
        else if (!use02 && edges.count(edgeKey(f[1], f[3]))) use02 = true;
        if (use02) {
            t.faces.push_back({f[0], f[1], f[2]}), t.faces.push_back({f[0], f[2], f[3]});
            edges.insert(edgeKey(f[0], f[2]));
        } else {
            t.faces.push_back({f[1], f[2], f[3]}), t.faces.push_back({f[1], f[3], f[0]});
            edges.insert(edgeKey(f[1], f[3]));
        }
    }
    return t;
}

} // namespace vitrine::pipeline::quad
