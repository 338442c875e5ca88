// Feathering along the seams (docs/texture.md, "Seams"): after levelling, each region's photo is blended
// with the photo of the region across the seam inside a strip of half-width w, with weight
// clamp(0.5 - s / 2w, 0, 1), s the signed geodesic distance to the region's boundary (< 0 inside). Both
// sides weigh 0.5 on the seam itself, so a residual step becomes a ramp 2w wide. Distances are Dijkstra's
// along the master's edges, from each region's boundary vertices, cut off at w; outside a region its
// photo is levelled with the gain of the nearest boundary vertex.
#include "texture_internal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace vitrine::pipeline::texture::detail {

Feather buildFeather(const master::TriMesh& mesh, const VertexLabels& L, float w) {
    const size_t nv = mesh.positions.size();
    // Vertex adjacency (CSR).
    std::vector<std::uint32_t> deg(nv + 1, 0);
    for (const auto& F : mesh.faces)
        for (int k = 0; k < 3; ++k) ++deg[F[size_t(k)] + 1], ++deg[F[size_t(k + 1) % 3] + 1];
    for (size_t v = 0; v < nv; ++v) deg[v + 1] += deg[v];
    std::vector<std::uint32_t> adj(deg[nv]), fill(deg.begin(), deg.end() - 1);
    for (const auto& F : mesh.faces)
        for (int k = 0; k < 3; ++k) {
            const auto a = F[size_t(k)], b = F[size_t(k + 1) % 3];
            adj[fill[a]++] = b, adj[fill[b]++] = a;
        }
    // Boundary vertices of each label's region.
    std::int32_t maxLabel = -1;
    for (auto l : L.label) maxLabel = std::max(maxLabel, l);
    std::vector<std::vector<std::uint32_t>> sources(size_t(maxLabel + 1));
    for (size_t v = 0; v < nv; ++v)
        for (auto i = L.offset[v]; i < L.offset[v + 1]; ++i)
            if (!L.interior[i]) sources[size_t(L.label[i])].push_back(std::uint32_t(v));

    std::vector<std::vector<FeatherEntry>> per(nv);
    std::vector<float> dist(nv, std::numeric_limits<float>::infinity());
    std::vector<std::uint32_t> from(nv), touched;
    using Item = std::pair<float, std::uint32_t>;
    for (size_t l = 0; l < sources.size(); ++l) {
        if (sources[l].empty()) continue;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
        for (auto v : sources[l]) dist[v] = 0, from[v] = v, touched.push_back(v), q.emplace(0.0f, v);
        while (!q.empty()) {
            const auto [d, v] = q.top();
            q.pop();
            if (d > dist[v]) continue;
            for (auto i = deg[v]; i < deg[v + 1]; ++i) {
                const auto u = adj[i];
                const float nd = d + float(glm::length(mesh.positions[u] - mesh.positions[v]));
                if (nd >= w || nd >= dist[u]) continue;
                if (std::isinf(dist[u])) touched.push_back(u);
                dist[u] = nd, from[u] = from[v];
                q.emplace(nd, u);
            }
        }
        for (auto v : touched) {
            const int own = L.find(v, std::int32_t(l));
            FeatherEntry e;
            e.label = std::int32_t(l);
            if (own >= 0) {
                e.s = L.interior[size_t(own)] ? -dist[v] : 0.0f;
                e.gain = L.gain[size_t(own)];
            } else {
                e.s = dist[v];
                const int src = L.find(from[v], std::int32_t(l));
                e.gain = src >= 0 ? L.gain[size_t(src)] : glm::vec3(0.0f);
            }
            per[v].push_back(e);
            dist[v] = std::numeric_limits<float>::infinity();
        }
        touched.clear();
    }
    Feather out;
    out.w = w;
    out.offset.assign(nv + 1, 0);
    for (size_t v = 0; v < nv; ++v) {
        out.entries.insert(out.entries.end(), per[v].begin(), per[v].end());
        out.offset[v + 1] = std::uint32_t(out.entries.size());
    }
    return out;
}

} // namespace vitrine::pipeline::texture::detail
