// Chart topology: disk test, connected pieces and the median cut (uv_detail.h).
#include "uv_detail.h"

#include <Eigen/Dense>

#include <algorithm>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

namespace vitrine::pipeline::uv::detail {

namespace {
std::uint64_t edgeKey(std::uint32_t u, std::uint32_t v) {
    return (std::uint64_t(std::min(u, v)) << 32) | std::max(u, v);
}
} // namespace

std::vector<std::vector<std::uint32_t>> connectedPieces(const MeshInfo& info, const std::vector<std::uint32_t>& faces) {
    std::unordered_map<std::uint32_t, int> piece; // face -> piece id, -1 unvisited
    piece.reserve(faces.size() * 2);
    for (auto f : faces) piece[f] = -1;
    std::vector<std::vector<std::uint32_t>> out;
    std::vector<std::uint32_t> stack;
    for (auto seed : faces) {
        if (piece[seed] >= 0) continue;
        const int id = int(out.size());
        out.emplace_back();
        piece[seed] = id;
        stack.assign(1, seed);
        while (!stack.empty()) {
            const std::uint32_t f = stack.back();
            stack.pop_back();
            out[id].push_back(f);
            for (int g : info.neighbour[f]) {
                if (g < 0) continue;
                auto it = piece.find(std::uint32_t(g));
                if (it != piece.end() && it->second < 0) it->second = id, stack.push_back(std::uint32_t(g));
            }
        }
    }
    return out;
}

bool isDisk(const MeshInfo& info, const std::vector<std::uint32_t>& faces) {
    if (faces.empty()) return false;
    if (connectedPieces(info, faces).size() != 1) return false;
    const auto& mesh = *info.mesh;
    std::unordered_set<std::uint32_t> inChart(faces.begin(), faces.end());
    std::unordered_map<std::uint64_t, int> edgeUse;
    std::unordered_set<std::uint32_t> verts;
    edgeUse.reserve(faces.size() * 3);
    for (auto f : faces)
        for (int k = 0; k < 3; ++k) {
            verts.insert(mesh.faces[f][k]);
            ++edgeUse[edgeKey(mesh.faces[f][k], mesh.faces[f][(k + 1) % 3])];
        }
    // Boundary edges: used once. An edge used twice must join adjacent (consistently oriented) faces.
    std::unordered_map<std::uint32_t, std::uint32_t> parent;
    auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    size_t boundaryEdges = 0;
    for (auto f : faces)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t u = mesh.faces[f][k], v = mesh.faces[f][(k + 1) % 3];
            const int use = edgeUse[edgeKey(u, v)];
            const int g = info.neighbour[f][k];
            const bool interior = g >= 0 && inChart.count(std::uint32_t(g));
            if (use > 2 || (use == 2 && !interior)) return false;
            if (use == 1) {
                ++boundaryEdges;
                if (!parent.count(u)) parent[u] = u;
                if (!parent.count(v)) parent[v] = v;
                parent[find(u)] = find(v);
            }
        }
    if (boundaryEdges == 0) return false; // closed
    std::unordered_set<std::uint32_t> roots;
    for (auto& [v, p] : parent) roots.insert(find(v));
    if (roots.size() != 1) return false;
    const long long chi = (long long)verts.size() - (long long)edgeUse.size() + (long long)faces.size();
    return chi == 1;
}

std::vector<std::vector<std::uint32_t>> splitChart(const MeshInfo& info, const std::vector<std::uint32_t>& faces) {
    // Principal axis of the area-weighted face centroids.
    glm::dvec3 mean(0);
    double w = 0;
    for (auto f : faces) mean += info.centroid[f] * (info.area[f] + 1e-12), w += info.area[f] + 1e-12;
    mean /= w;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (auto f : faces) {
        const glm::dvec3 d = info.centroid[f] - mean;
        const Eigen::Vector3d e(d.x, d.y, d.z);
        cov += (info.area[f] + 1e-12) * e * e.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    const Eigen::Vector3d axis = es.eigenvectors().col(2);
    std::vector<std::pair<double, std::uint32_t>> proj;
    proj.reserve(faces.size());
    for (auto f : faces) {
        const glm::dvec3 d = info.centroid[f] - mean;
        proj.push_back({d.x * axis.x() + d.y * axis.y() + d.z * axis.z(), f});
    }
    const size_t half = proj.size() / 2;
    std::nth_element(proj.begin(), proj.begin() + half, proj.end());
    std::vector<std::uint32_t> a, b;
    for (size_t i = 0; i < proj.size(); ++i) (i < half ? a : b).push_back(proj[i].second);
    std::vector<std::vector<std::uint32_t>> out;
    for (auto* side : {&a, &b})
        for (auto& p : connectedPieces(info, *side)) out.push_back(std::move(p));
    return out;
}

} // namespace vitrine::pipeline::uv::detail
