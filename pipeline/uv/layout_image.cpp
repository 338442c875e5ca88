// renderAtlasLayout (atlas.h): a picture of the chart layout for reports and inspection.
#include "uv_detail.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace vitrine::pipeline::uv {

namespace {

glm::vec3 chartColour(std::uint32_t c) {
    // Hues spread by the golden angle; saturation and value alternate so that neighbours differ.
    const float h = std::fmod(float(c) * 0.618034f, 1.0f) * 6.0f, s = c % 2 ? 0.55f : 0.75f, v = c % 3 ? 0.95f : 0.8f;
    const int i = int(h);
    const float f = h - float(i), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    switch (i % 6) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
    }
}

void put(ImageData& img, int x, int y, const glm::vec3& c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    for (int k = 0; k < 3; ++k) img.set(x, y, k, c[k]);
}

void line(ImageData& img, glm::vec2 a, glm::vec2 b, const glm::vec3& c) {
    const int steps = std::max(1, int(std::ceil(std::max(std::abs(b.x - a.x), std::abs(b.y - a.y)))));
    for (int i = 0; i <= steps; ++i) {
        const glm::vec2 p = a + (b - a) * (float(i) / float(steps));
        put(img, int(std::floor(p.x)), int(std::floor(p.y)), c);
    }
}

} // namespace

ImageData renderAtlasLayout(const Atlas& atlas, int size) {
    size = std::clamp(size, 16, 8192);
    ImageData img(size, size, 3, PixelType::U8);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) put(img, x, y, glm::vec3(0.15f));
    const auto& prim = atlas.primitive;
    const size_t nt = prim.indices.size() / 3;
    auto P = [&](std::uint32_t i) { return prim.uv0[i] * float(size); };
    for (size_t t = 0; t < nt; ++t) {
        const glm::vec2 a = P(prim.indices[3 * t]), b = P(prim.indices[3 * t + 1]), c = P(prim.indices[3 * t + 2]);
        const glm::vec3 col = chartColour(t < atlas.chartOfFace.size() ? atlas.chartOfFace[t] : 0);
        const float area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
        if (area == 0) continue;
        const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x})))), x1 = std::min(size - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
        const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y})))), y1 = std::min(size - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const glm::vec2 p(float(x) + 0.5f, float(y) + 0.5f);
                const float w0 = ((b.x - p.x) * (c.y - p.y) - (c.x - p.x) * (b.y - p.y)) / area;
                const float w1 = ((c.x - p.x) * (a.y - p.y) - (a.x - p.x) * (c.y - p.y)) / area;
                if (w0 >= 0 && w1 >= 0 && w0 + w1 <= 1) put(img, x, y, col);
            }
    }
    // Edges: an edge used once in the split primitive is a chart border (or a mesh boundary).
    std::unordered_map<std::uint64_t, int> use;
    auto key = [](std::uint32_t u, std::uint32_t v) { return (std::uint64_t(std::min(u, v)) << 32) | std::max(u, v); };
    for (size_t t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) ++use[key(prim.indices[3 * t + k], prim.indices[3 * t + (k + 1) % 3])];
    if (size >= 512)
        for (size_t t = 0; t < nt; ++t) {
            const glm::vec3 col = chartColour(t < atlas.chartOfFace.size() ? atlas.chartOfFace[t] : 0) * 0.7f;
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t u = prim.indices[3 * t + k], v = prim.indices[3 * t + (k + 1) % 3];
                if (use[key(u, v)] > 1) line(img, P(u), P(v), col);
            }
        }
    for (size_t t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t u = prim.indices[3 * t + k], v = prim.indices[3 * t + (k + 1) % 3];
            if (use[key(u, v)] == 1) line(img, P(u), P(v), glm::vec3(0));
        }
    return img;
}

} // namespace vitrine::pipeline::uv
