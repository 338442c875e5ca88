// Global colour levelling (Waechter et al. 2014 §5; after Lempitsky & Ivanov 2007, "Seamless mosaicing
// of image-based texture maps"): every vertex gets, for each photo that colours a face around it, an
// offset g in log colour, found by least squares so that
//   sum over seam vertices and label pairs (f_a + g_a - f_b - g_b)^2
//   + levelSmoothness * sum over edges inside a region (g_v1 - g_v2)^2 + eps * sum g^2
// is smallest: the two sides of every seam meet, and the correction varies slowly inside a region.
// f is the photo's log colour at the vertex after the photo's overall gain (candidates.cpp). Log colour
// makes the offsets exposure gains, which is what differs between photos (the flash, the auto exposure).
// Solved per channel by conjugate gradients on the normal equations (Eigen).
#include "texture_internal.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::texture::detail {

VertexLabels vertexLabels(const master::TriMesh& mesh, const std::vector<std::int32_t>& faceLabel) {
    const size_t nv = mesh.positions.size();
    std::vector<std::uint32_t> count(nv + 1, 0);
    for (const auto& F : mesh.faces)
        for (auto v : F) ++count[v + 1];
    for (size_t v = 0; v < nv; ++v) count[v + 1] += count[v];
    std::vector<std::uint32_t> ring(count[nv]), fill(count.begin(), count.end() - 1);
    for (size_t f = 0; f < mesh.faces.size(); ++f)
        for (auto v : mesh.faces[f]) ring[fill[v]++] = std::uint32_t(f);
    VertexLabels out;
    out.offset.assign(nv + 1, 0);
    std::vector<std::int32_t> ls;
    for (size_t v = 0; v < nv; ++v) {
        ls.clear();
        bool mixed = false;
        for (auto i = count[v]; i < count[v + 1]; ++i) {
            const std::int32_t l = faceLabel[ring[i]];
            if (!ls.empty() && l != ls.front()) mixed = true;
            if (std::find(ls.begin(), ls.end(), l) == ls.end()) ls.push_back(l);
        }
        for (auto l : ls)
            if (l >= 0) out.label.push_back(l), out.interior.push_back(mixed ? 0 : 1);
        out.offset[v + 1] = std::uint32_t(out.label.size());
    }
    out.gain.assign(out.label.size(), glm::vec3(0.0f));
    return out;
}

LevellingStats levelColours(const master::TriMesh& mesh, const std::vector<PhotoView>& views, const std::vector<ViewMaps>& maps,
                            const std::vector<glm::vec3>& viewGain, const ProjectSettings& s, VertexLabels& L) {
    const size_t nv = mesh.positions.size(), n = L.label.size();
    // Observations: each (vertex, photo) pair's log colour, where the photo sees the vertex.
    std::vector<glm::vec3> f(n, glm::vec3(0.0f));
    std::vector<std::uint8_t> seen(n, 0);
    for (size_t v = 0; v < nv; ++v)
        for (auto i = L.offset[v]; i < L.offset[v + 1]; ++i) {
            const PhotoView& view = views[size_t(L.label[i])];
            glm::dvec2 px;
            double z;
            if (!project(view, mesh.positions[v], px, z) || !inside(view, px, 2.0) || !visible(view, maps[size_t(L.label[i])], px, z))
                continue;
            // The low-pass photo, so that neither noise nor the finest texture sets a region's gain.
            const glm::vec3 c = sampleLow(maps[size_t(L.label[i])], px);
            f[i] = logColour(c) - viewGain[size_t(L.label[i])];
            seen[i] = 1;
        }
    LevellingStats stats;
    using Triplet = Eigen::Triplet<double>;
    std::vector<Triplet> t;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(Eigen::Index(n), 3);
    auto pair = [&](size_t a, size_t b, double w, const glm::vec3& r) { // w (g_a - g_b - r)^2
        t.emplace_back(Eigen::Index(a), Eigen::Index(a), w), t.emplace_back(Eigen::Index(b), Eigen::Index(b), w);
        t.emplace_back(Eigen::Index(a), Eigen::Index(b), -w), t.emplace_back(Eigen::Index(b), Eigen::Index(a), -w);
        for (int c = 0; c < 3; ++c) rhs(Eigen::Index(a), c) += w * r[c], rhs(Eigen::Index(b), c) -= w * r[c];
    };
    std::vector<std::pair<std::uint32_t, std::uint32_t>> seams;
    for (size_t v = 0; v < nv; ++v)
        for (auto a = L.offset[v]; a < L.offset[v + 1]; ++a)
            for (auto b = a + 1; b < L.offset[v + 1]; ++b)
                if (seen[a] && seen[b]) {
                    pair(a, b, 1.0, f[b] - f[a]);
                    seams.emplace_back(a, b);
                }
    std::vector<std::uint64_t> edges;
    for (const auto& F : mesh.faces)
        for (int k = 0; k < 3; ++k) {
            const auto a = std::min(F[size_t(k)], F[size_t(k + 1) % 3]), b = std::max(F[size_t(k)], F[size_t(k + 1) % 3]);
            edges.push_back((std::uint64_t(a) << 32) | b);
        }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const auto e : edges) {
        const auto a = std::uint32_t(e >> 32), b = std::uint32_t(e & 0xffffffffu);
        for (auto i = L.offset[a]; i < L.offset[a + 1]; ++i)
            if (const int j = L.find(b, L.label[i]); j >= 0) pair(i, size_t(j), s.levelSmoothness, glm::vec3(0.0f));
    }
    for (size_t i = 0; i < n; ++i) t.emplace_back(Eigen::Index(i), Eigen::Index(i), 1e-3);
    stats.seamPairs = seams.size();
    if (!seams.empty() && s.level) {
        Eigen::SparseMatrix<double> N{Eigen::Index(n), Eigen::Index(n)};
        N.setFromTriplets(t.begin(), t.end());
        Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
        cg.setMaxIterations(1000);
        cg.setTolerance(1e-6);
        cg.compute(N);
        const Eigen::MatrixXd g = cg.solve(rhs);
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c)
                if (std::isfinite(g(Eigen::Index(i), c))) L.gain[i][c] = float(g(Eigen::Index(i), c));
    }
    for (const auto& [a, b] : seams) {
        const glm::vec3 d0 = glm::abs(f[a] - f[b]), d1 = glm::abs(f[a] + L.gain[a] - f[b] - L.gain[b]);
        stats.before += (d0.r + d0.g + d0.b) / 3.0, stats.after += (d1.r + d1.g + d1.b) / 3.0;
    }
    if (!seams.empty()) stats.before /= double(seams.size()), stats.after /= double(seams.size());
    return stats;
}

} // namespace vitrine::pipeline::texture::detail
