// Bitmap chart packer (uv_detail.h), the refinement step after the horizon packer (pack.cpp): each
// chart is rasterised conservatively into cells (every cell any of its triangles touches, 1e-3 texel
// margin), dilated by d cells (Chebyshev), and placed at the lowest, then leftmost, free position of
// an occupancy bitmap, trying the four 90-degree rotations (keeping the lowest top). Unlike the
// horizon, the bitmap lets charts nest into each other's concavities (the approach of xatlas's and
// Lévy et al. 2002's successors; no code taken from them).
#include "uv_detail.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace vitrine::pipeline::uv::detail {

namespace {

struct Mask {
    int width = 0, height = 0, words = 0; // cells, 64-bit words per row
    std::vector<std::uint64_t> bits;      // height * words
    std::vector<int> rowOrder;            // rows by decreasing population: most likely to collide first
    std::vector<int> runLo, runHi;        // per row: its bits are the one run [runLo, runHi], else runLo = -1
    int leadCount = 0;                    // population of rowOrder[0]
    glm::dvec2 offset;                    // local texel = rotate90(uv, r) * s + offset
    std::uint64_t* row(int r) { return bits.data() + size_t(r) * words; }
    const std::uint64_t* row(int r) const { return bits.data() + size_t(r) * words; }
};

Mask makeMask(const Chart& c, int r, double s, const PackGrid& g) {
    Mask m;
    const int ct = g.ct, d = g.d;
    const double eps = 1e-3;
    glm::dvec2 lo(1e300), hi(-1e300);
    std::vector<glm::dvec2> q(c.uv.size());
    for (size_t i = 0; i < q.size(); ++i) q[i] = rotate90(c.uv[i], r) * s, lo = glm::min(lo, q[i]), hi = glm::max(hi, q[i]);
    m.offset = glm::dvec2(d * ct) - lo;
    for (auto& p : q) p += m.offset;
    m.width = int(std::floor((hi.x - lo.x + d * ct + eps) / ct)) + 1 + d;
    m.height = int(std::floor((hi.y - lo.y + d * ct + eps) / ct)) + 1 + d;
    m.words = (m.width + 63) / 64;
    m.bits.assign(size_t(m.height) * m.words, 0);
    for (const auto& L : c.local) {
        const glm::dvec2 v[3] = {q[L[0]], q[L[1]], q[L[2]]};
        const double x0 = std::min({v[0].x, v[1].x, v[2].x}) - eps, x1 = std::max({v[0].x, v[1].x, v[2].x}) + eps;
        for (int col = std::max(0, int(std::floor(x0 / ct))); col <= std::min(m.width - 1, int(std::floor(x1 / ct))); ++col) {
            const double sa = col * ct - eps, sb = (col + 1) * ct + eps;
            double ymin = 1e300, ymax = -1e300;
            for (int e = 0; e < 3; ++e) {
                double ya, yb;
                if (!clipToSlab(v[e], v[(e + 1) % 3], sa, sb, ya, yb)) continue;
                ymin = std::min({ymin, ya, yb}), ymax = std::max({ymax, ya, yb});
            }
            if (ymin > ymax) continue;
            const int r0 = std::max(0, int(std::floor((ymin - eps) / ct))), r1 = std::min(m.height - 1, int(std::floor((ymax + eps) / ct)));
            for (int row = r0; row <= r1; ++row) m.row(row)[col >> 6] |= std::uint64_t(1) << (col & 63);
        }
    }
    // Dilation by d: horizontal (shift-or, d times), then vertical (or of rows within d).
    std::vector<std::uint64_t> tmp(m.words);
    for (int row = 0; row < m.height; ++row) {
        std::uint64_t* w = m.row(row);
        for (int k = 0; k < d; ++k) {
            for (int j = 0; j < m.words; ++j) {
                const std::uint64_t left = (w[j] << 1) | (j > 0 ? w[j - 1] >> 63 : 0);
                const std::uint64_t right = (w[j] >> 1) | (j + 1 < m.words ? w[j + 1] << 63 : 0);
                tmp[j] = w[j] | left | right;
            }
            std::copy(tmp.begin(), tmp.end(), w);
        }
    }
    std::vector<std::uint64_t> v(m.bits.size(), 0);
    for (int row = 0; row < m.height; ++row)
        for (int k = std::max(0, row - d); k <= std::min(m.height - 1, row + d); ++k)
            for (int j = 0; j < m.words; ++j) v[size_t(row) * m.words + j] |= m.row(k)[j];
    m.bits = std::move(v);
    std::vector<std::pair<int, int>> pop;
    for (int row = 0; row < m.height; ++row) {
        int n = 0;
        for (int j = 0; j < m.words; ++j) n += std::popcount(m.row(row)[j]);
        if (n > 0) pop.push_back({-n, row});
    }
    std::sort(pop.begin(), pop.end());
    for (auto [n, row] : pop) m.rowOrder.push_back(row);
    if (!pop.empty()) m.leadCount = -pop[0].first;
    m.runLo.assign(m.height, -1), m.runHi.assign(m.height, -1);
    for (int r : m.rowOrder) {
        int first = -1, last = -1, count = 0;
        for (int x = 0; x < m.width; ++x)
            if ((m.row(r)[x >> 6] >> (x & 63)) & 1) last = x, first = first < 0 ? x : first, ++count;
        if (count == last - first + 1) m.runLo[r] = first, m.runHi[r] = last;
    }
    return m;
}

class Occupancy {
public:
    explicit Occupancy(int grid) : m_grid(grid), m_words(grid / 64 + 2), m_bits(size_t(grid) * m_words, 0), m_free(grid, grid) {}
    int freeCells(int y) const { return m_free[y]; }
    // 0 when the mask fits at (x, y); else how far x may advance before it could fit (>= 1): past the
    // last occupied cell under the first colliding row when that row is one run, else 1.
    int collision(const Mask& m, int x, int y) const {
        const int wx = x >> 6, sh = x & 63;
        for (int r : m.rowOrder) {
            if (m.runLo[r] >= 0) {
                const int p = lastSet(y + r, x + m.runLo[r], x + m.runHi[r]);
                if (p >= 0) return p - m.runLo[r] + 1 - x;
                continue;
            }
            const std::uint64_t* a = m_bits.data() + size_t(y + r) * m_words + wx;
            const std::uint64_t* b = m.row(r);
            for (int j = 0; j < m.words; ++j) {
                if (a[j] & (b[j] << sh)) return 1;
                if (sh && (a[j + 1] & (b[j] >> (64 - sh)))) return 1;
            }
        }
        return 0;
    }
    void place(const Mask& m, int x, int y) {
        const int wx = x >> 6, sh = x & 63;
        for (int r = 0; r < m.height; ++r) {
            std::uint64_t* a = m_bits.data() + size_t(y + r) * m_words + wx;
            const std::uint64_t* b = m.row(r);
            for (int j = 0; j < m.words; ++j) {
                m_free[y + r] -= std::popcount(b[j]);
                a[j] |= b[j] << sh;
                if (sh) a[j + 1] |= b[j] >> (64 - sh);
            }
        }
    }
    // The highest occupied cell of row y in [lo, hi], or -1.
    int lastSet(int y, int lo, int hi) const {
        const std::uint64_t* a = m_bits.data() + size_t(y) * m_words;
        for (int w = hi >> 6; w >= (lo >> 6); --w) {
            std::uint64_t bits = a[w];
            if (w == (hi >> 6) && (hi & 63) != 63) bits &= (std::uint64_t(1) << ((hi & 63) + 1)) - 1;
            if (w == (lo >> 6)) bits &= ~std::uint64_t(0) << (lo & 63);
            if (bits) return w * 64 + 63 - std::countl_zero(bits);
        }
        return -1;
    }
    int grid() const { return m_grid; }

private:
    int m_grid, m_words;
    std::vector<std::uint64_t> m_bits;
    std::vector<int> m_free; // free cells per row
};

} // namespace

bool packBitmap(const std::vector<Chart>& charts, const std::vector<size_t>& order, double scale, const PackGrid& g,
                std::vector<ChartPlacement>& out) {
    Occupancy occ(g.grid);
    out.assign(charts.size(), {});
    for (size_t ci : order) {
        int bestTop = g.grid + 1, bestX = 0, bestY = 0, bestR = -1;
        Mask best;
        for (int r = 0; r < 4; ++r) {
            Mask m = makeMask(charts[ci], r, scale, g);
            if (m.width > g.grid || m.height > g.grid || m.rowOrder.empty()) continue;
            bool found = false;
            for (int y = 0; y + m.height <= g.grid && y + m.height < bestTop && !found; ++y)
                for (int x = 0; x + m.width <= g.grid && occ.freeCells(y + m.rowOrder[0]) >= m.leadCount;) {
                    const int step = occ.collision(m, x, y);
                    if (step == 0) {
                        bestTop = y + m.height, bestX = x, bestY = y, bestR = r, found = true;
                        break;
                    }
                    x += step;
                }
            if (found) best = std::move(m);
        }
        if (bestR < 0) return false;
        occ.place(best, bestX, bestY);
        out[ci] = {bestR, glm::dvec2(double(bestX) * g.ct, double(bestY) * g.ct) + best.offset};
    }
    return true;
}

} // namespace vitrine::pipeline::uv::detail
