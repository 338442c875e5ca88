#include "vitrine/pipeline/master/classify.h"

#include "vitrine/pipeline/master/repair.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_set>

namespace vitrine::pipeline::master {

Classification classify(const TriMesh& m, const ClassifySettings& s) {
    Classification c;
    c.box = bounds(m);
    c.diagonal = c.box.diagonal();
    c.meanEdge = meanEdgeLength(m);
    c.resolutionRatio = c.meanEdge > 0 ? c.diagonal / c.meanEdge : 0;
    glm::dvec3 e = c.box.size();
    double ext[3] = {e.x, e.y, e.z};
    std::sort(ext, ext + 3, std::greater<double>());
    c.e2OverE1 = ext[0] > 0 ? ext[1] / ext[0] : 0;
    c.e3OverE1 = ext[0] > 0 ? ext[2] / ext[0] : 0;
    c.distribution = c.e2OverE1 < 0.2 ? "1D" : c.e3OverE1 < 0.2 ? "2D" : "3D";

    c.vertices = m.positions.size();
    c.faces = m.faces.size();
    std::unordered_set<std::uint64_t> edges;
    edges.reserve(m.faces.size() * 2);
    std::vector<std::uint32_t> parent(m.positions.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t x) { while (parent[x] != x) x = parent[x] = parent[parent[x]]; return x; };
    std::vector<char> used(m.positions.size(), 0);
    for (const auto& f : m.faces)
        for (int k = 0; k < 3; ++k) {
            std::uint32_t a = f[k], b = f[(k + 1) % 3];
            used[a] = 1;
            parent[find(a)] = find(b);
            if (a > b) std::swap(a, b);
            edges.insert((std::uint64_t(a) << 32) | b);
        }
    c.edges = edges.size();
    for (std::uint32_t v = 0; v < m.positions.size(); ++v) c.components += used[v] && find(v) == v;
    c.boundaryLoops = boundaryLoops(m).size();
    c.closed = c.boundaryLoops == 0;
    c.eulerCharacteristic = (long long)c.vertices - (long long)c.edges + (long long)c.faces;
    c.genus = std::max(0LL, (2 * (long long)c.components - c.eulerCharacteristic - (long long)c.boundaryLoops) / 2);
    c.area = surfaceArea(m);
    c.volume = c.closed ? signedVolume(m) : 0.0;

    const double sRes = std::clamp(std::log10(std::max(c.resolutionRatio, 1.0)) - 1.0, 0.0, 3.0);
    const double sDist = c.distribution == "1D" ? 0 : c.distribution == "2D" ? 1 : 2;
    const double sTopo = std::min(3.0, std::log2(1.0 + double(c.genus) + double(c.boundaryLoops)));
    c.score = sRes + sDist + sTopo;

    c.targetEdge = c.meanEdge;
    c.maxDistance = std::min(s.sculptureBound, c.diagonal / 4000.0);
    c.midTriangles = size_t(std::clamp(50000.0 * std::pow(2.0, c.score / 2.0), 20000.0, 1000000.0));
    // A derived model is lighter than its master: at most half of its triangles (a mid-poly LoD as heavy as
    // the master would be a copy, not a derived model).
    c.midTriangles = std::min(c.midTriangles, std::max<size_t>(c.faces / 2, 4));
    c.lowTriangles = std::max<size_t>(c.midTriangles / 10, std::min<size_t>(c.faces, 1000));
    c.lowTriangles = std::min(c.lowTriangles, c.midTriangles); // never heavier than the mid level (tiny models)
    c.normalMapExponent = 13;
    for (int n = 8; n <= 13; ++n)
        if (double(c.faces) <= std::ldexp(1.0, 2 * n) / 100.0 * s.fillRatePercent) { c.normalMapExponent = n; break; }
    c.normalMapSize = 1 << c.normalMapExponent;
    return c;
}

} // namespace vitrine::pipeline::master
