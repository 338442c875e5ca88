// Global colour levelling (Waechter et al. 2014 §5; after Lempitsky & Ivanov 2007, "Seamless mosaicing
// of image-based texture maps"): every vertex gets, for each photo that colours a face around it, an
// offset g in log colour, found by least squares so that
//   sum over seam vertices and label pairs (f_a + g_a - f_b - g_b)^2
//   + levelSmoothness * sum over edges inside a region (g_v1 - g_v2)^2 + eps * sum g^2
// is smallest: the two sides of every seam meet, and the correction varies slowly inside a region.
// f is the photo's log luminance at the vertex after the photo's overall gain (candidates.cpp). Log makes
// the offsets exposure gains, which is what differs locally between photos (the flash, the auto exposure,
// vignetting); a photo's white balance is its overall gain's, per channel, from medians over every face
// it sees. Levelling each channel on its own let a dark channel's noise, large in log (cyan's red is
// about 0, a chart's frame 0.007), set a region's gain for that channel alone: a ColorChecker on the
// turntable came out 7 % low in red and high in green (tests/texture/shading_test.cpp). So the gain is
// one for all three channels, and each seam term is weighted by 1 / (1 + (s / Y)^2), Y the darker side's
// luminance and s = kSeamNoise, the inverse of the log difference's variance under read noise.
// Solved by conjugate gradients on the normal equations (Eigen).
#include "texture_internal.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::texture::detail {

namespace {
// Linear luminance at which a seam's log difference is as uncertain as it is worth: about ten times the
// read noise of a phone's JPEG (sigma about 0.002 in linear light at base ISO).
constexpr double kSeamNoise = 0.02;
} // namespace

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
    // Observations: each (vertex, photo) pair's luminance (after the photo's gain) and its log, where the
    // photo sees the vertex.
    std::vector<double> f(n, 0.0), y(n, 0.0);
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
            y[i] = luminance(glm::max(c, glm::vec3(0.0f)) * glm::exp(-viewGain[size_t(L.label[i])]));
            f[i] = std::log(y[i] + double(kLogFloor));
            seen[i] = 1;
        }
    LevellingStats stats;
    using Triplet = Eigen::Triplet<double>;
    std::vector<Triplet> t;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(Eigen::Index(n));
    auto pair = [&](size_t a, size_t b, double w, double r) { // w (g_a - g_b - r)^2
        t.emplace_back(Eigen::Index(a), Eigen::Index(a), w), t.emplace_back(Eigen::Index(b), Eigen::Index(b), w);
        t.emplace_back(Eigen::Index(a), Eigen::Index(b), -w), t.emplace_back(Eigen::Index(b), Eigen::Index(a), -w);
        rhs(Eigen::Index(a)) += w * r, rhs(Eigen::Index(b)) -= w * r;
    };
    std::vector<std::pair<std::uint32_t, std::uint32_t>> seams;
    for (size_t v = 0; v < nv; ++v)
        for (auto a = L.offset[v]; a < L.offset[v + 1]; ++a)
            for (auto b = a + 1; b < L.offset[v + 1]; ++b)
                if (seen[a] && seen[b]) {
                    const double dark = kSeamNoise / std::max(std::min(y[a], y[b]), 1e-6);
                    pair(a, b, 1.0 / (1.0 + dark * dark), f[b] - f[a]);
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
            if (const int j = L.find(b, L.label[i]); j >= 0) pair(i, size_t(j), s.levelSmoothness, 0.0);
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
        const Eigen::VectorXd g = cg.solve(rhs);
        for (size_t i = 0; i < n; ++i)
            if (std::isfinite(g(Eigen::Index(i)))) L.gain[i] = glm::vec3(float(g(Eigen::Index(i))));
    }
    for (const auto& [a, b] : seams) {
        stats.before += std::abs(f[a] - f[b]), stats.after += std::abs(f[a] + double(L.gain[a].r) - f[b] - double(L.gain[b].r));
    }
    if (!seams.empty()) stats.before /= double(seams.size()), stats.after /= double(seams.size());
    return stats;
}

} // namespace vitrine::pipeline::texture::detail
