// View selection (Waechter et al. 2014 §4): one photo per master face, minimising
//   E(l) = sum_f D_f(l_f) + lambda * sum_{f~g} [l_f != l_g]
// with D_f(l) = 1 - q_f(l) / max_l q_f(l) (the quality of candidates.cpp, normalised per face) and a
// Potts penalty between faces that share an edge. Minimised by min-sum loopy belief propagation
// (Felzenszwalb & Huttenlocher 2006, "Efficient belief propagation for early vision": with a Potts
// pairwise term each message costs O(labels)), with sequential forward and backward sweeps.
#include "texture_internal.h"

#include <algorithm>
#include <limits>
#include <unordered_map>

namespace vitrine::pipeline::texture::detail {

FaceGraph buildFaceGraph(const master::TriMesh& mesh) {
    FaceGraph g;
    g.neighbours.assign(mesh.faces.size(), {-1, -1, -1});
    std::unordered_map<std::uint64_t, std::uint32_t> half; // directed edge (a, b) -> face * 3 + side
    half.reserve(mesh.faces.size() * 3);
    auto key = [](std::uint32_t a, std::uint32_t b) { return (std::uint64_t(a) << 32) | b; };
    for (size_t f = 0; f < mesh.faces.size(); ++f)
        for (int k = 0; k < 3; ++k) half.emplace(key(mesh.faces[f][k], mesh.faces[f][(k + 1) % 3]), std::uint32_t(f * 3 + size_t(k)));
    for (size_t f = 0; f < mesh.faces.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            // The neighbour walks the edge the other way round (a consistently oriented manifold; elsewhere no
            // neighbour, which only weakens the smoothness there).
            auto it = half.find(key(mesh.faces[f][(k + 1) % 3], mesh.faces[f][k]));
            if (it != half.end() && it->second / 3 != f) g.neighbours[f][size_t(k)] = std::int32_t(it->second / 3);
        }
    return g;
}

std::vector<std::int32_t> selectViews(const FaceCandidates& faces, const FaceGraph& graph, const ProjectSettings& s) {
    const size_t n = faces.size();
    const float lambda = float(s.smoothness);
    // Data costs and messages, laid out per face: label i of face f at base[f] + i; the message into f across
    // its side k at msg[(base[f] + i) * 3 + k].
    std::vector<std::uint32_t> base(n + 1, 0);
    for (size_t f = 0; f < n; ++f) base[f + 1] = base[f] + std::uint32_t(faces[f].size());
    std::vector<float> data(base[n]);
    std::vector<float> msg(3 * size_t(base.back()), 0.0f);
    for (size_t f = 0; f < n; ++f) {
        float qmax = 0;
        for (const auto& c : faces[f]) qmax = std::max(qmax, c.quality);
        for (size_t i = 0; i < faces[f].size(); ++i) data[base[f] + i] = qmax > 0 ? 1.0f - faces[f][i].quality / qmax : 1.0f;
    }
    // The side of g that faces f.
    auto sideOf = [&](size_t g, size_t f) {
        for (int k = 0; k < 3; ++k)
            if (graph.neighbours[g][size_t(k)] == std::int32_t(f)) return k;
        return -1;
    };
    std::vector<float> h;
    auto send = [&](size_t f, int k) { // message from f across its side k into its neighbour g
        const std::int32_t gi = graph.neighbours[f][size_t(k)];
        if (gi < 0 || faces[f].empty() || faces[size_t(gi)].empty()) return;
        const size_t g = size_t(gi);
        const int kg = sideOf(g, f);
        if (kg < 0) return;
        const size_t nf = faces[f].size();
        h.resize(nf);
        float hmin = std::numeric_limits<float>::infinity();
        for (size_t i = 0; i < nf; ++i) {
            float v = data[base[f] + i];
            for (int j = 0; j < 3; ++j)
                if (j != k) v += msg[(size_t(base[f]) + i) * 3 + size_t(j)];
            h[i] = v;
            hmin = std::min(hmin, v);
        }
        float mmin = std::numeric_limits<float>::infinity();
        for (size_t i = 0; i < faces[g].size(); ++i) {
            float m = hmin + lambda;
            for (size_t j = 0; j < nf; ++j)
                if (faces[f][j].view == faces[g][i].view) m = std::min(m, h[j]);
            msg[(size_t(base[g]) + i) * 3 + size_t(kg)] = m;
            mmin = std::min(mmin, m);
        }
        for (size_t i = 0; i < faces[g].size(); ++i) msg[(size_t(base[g]) + i) * 3 + size_t(kg)] -= mmin;
    };
    for (int it = 0; it < s.bpIterations; ++it) {
        if (it % 2 == 0)
            for (size_t f = 0; f < n; ++f)
                for (int k = 0; k < 3; ++k) send(f, k);
        else
            for (size_t f = n; f-- > 0;)
                for (int k = 0; k < 3; ++k) send(f, k);
    }
    std::vector<std::int32_t> label(n, -1);
    for (size_t f = 0; f < n; ++f) {
        float best = std::numeric_limits<float>::infinity();
        for (size_t i = 0; i < faces[f].size(); ++i) {
            const size_t at = size_t(base[f]) + i;
            const float b = data[at] + msg[at * 3] + msg[at * 3 + 1] + msg[at * 3 + 2];
            if (b < best) best = b, label[f] = faces[f][i].view;
        }
    }
    return label;
}

} // namespace vitrine::pipeline::texture::detail
