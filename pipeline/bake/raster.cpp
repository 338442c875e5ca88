// Rasterisation of the derived model's UV triangles onto the bake grid: for every texel centre
// ((x + 0.5) / res, (y + 0.5) / res) inside a triangle, the triangle and its barycentric weights (edge
// functions, Pineda 1988). Centres on a shared edge go to the first triangle that claims them.
#include "bake_internal.h"

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::bake::detail {

std::vector<TexelHit> rasterise(const std::vector<glm::vec2>& uv, const std::vector<std::uint32_t>& indices,
                                int res, std::size_t* overlaps) {
    std::vector<TexelHit> out(size_t(res) * res);
    std::size_t overlapping = 0;
    const double s = res;
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        const glm::dvec2 a = glm::dvec2(uv[indices[t]]) * s, b = glm::dvec2(uv[indices[t + 1]]) * s,
                         c = glm::dvec2(uv[indices[t + 2]]) * s;
        const double area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
        if (std::abs(area) < 1e-12) continue; // degenerate in UV: covers no texel
        const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}) - 0.5)));
        const int x1 = std::min(res - 1, int(std::ceil(std::max({a.x, b.x, c.x}) - 0.5)));
        const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y}) - 0.5)));
        const int y1 = std::min(res - 1, int(std::ceil(std::max({a.y, b.y, c.y}) - 0.5)));
        const double eps = -1e-9 * std::abs(area);
        // Distance (texels) from a centre to the edge opposite a vertex is w * |area| / |edge|: a centre more
        // than 1e-3 texel inside every edge is strictly inside.
        const double inside =
            1e-3 * std::max({glm::length(b - c), glm::length(c - a), glm::length(a - b)}) / std::abs(area);
        for (int y = y0; y <= y1; ++y) {
            for (int x = x0; x <= x1; ++x) {
                const glm::dvec2 p(x + 0.5, y + 0.5);
                // Weights of b and c (and a = 1 - wb - wc) from the signed sub-areas.
                const double wb = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / area;
                const double wc = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / area;
                const double wa = 1.0 - wb - wc;
                if (wa * std::abs(area) < eps || wb * std::abs(area) < eps || wc * std::abs(area) < eps)
                    continue;
                TexelHit& h = out[size_t(y) * res + x];
                if (h.tri >= 0) { // a second triangle: an overlap unless the centre is on a shared edge
                    overlapping += std::min({wa, wb, wc}) > inside ? 1 : 0;
                    continue;
                }
                h.tri = std::int32_t(t / 3);
                h.b1 = float(wb);
                h.b2 = float(wc);
            }
        }
    }
    if (overlaps) *overlaps = overlapping;
    return out;
}

} // namespace vitrine::pipeline::bake::detail
