// Chart packing (atlas.h, step 3; uv_detail.h).
//   Orientation: each chart is rotated to the minimal-area bounding box of its convex hull (one of the
//   hull's edge directions, Freeman & Shapira 1975), then stood upright (height >= width).
//   Placement: the "Tetris" horizon packer of Lévy et al. 2002 §5. The atlas is a grid of cells of
//   ct = max(1, size / 1024) texels (exact texels up to 1024^2; coarser cells keep 8k atlases fast and
//   only ever over-estimate coverage). Each chart is rasterised conservatively into per-column
//   [bottom, top] cell ranges (every cell its boundary touches, with a 1e-3 texel margin: a column's
//   extent is reached on the boundary) and dilated by
//   d = ceil(ceil(padding / ct) / 2) cells, so that two placed charts are at least padding texels apart.
//   Charts go in by decreasing height; for each of the four 90-degree rotations and every column x the
//   chart drops onto the horizon; the position with the lowest resulting top, then the least wasted
//   area under the chart, wins.
//   Scale: one scale s (texels per mm) for every chart (even texel density); the largest s that fits is
//   found by secant steps and bisection (ratio 1.01), then refined by the bitmap packer (pack_bitmap.cpp).
#include "uv_detail.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace vitrine::pipeline::uv::detail {

namespace {

std::vector<glm::dvec2> convexHull(std::vector<glm::dvec2> pts) {
    std::sort(pts.begin(), pts.end(), [](auto& a, auto& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    if (pts.size() < 3) return pts;
    std::vector<glm::dvec2> h(2 * pts.size());
    size_t k = 0;
    auto cross = [](const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
        return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
    };
    for (size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
        h[k++] = pts[i];
    }
    for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
        h[k++] = pts[i - 1];
    }
    h.resize(k - 1);
    return h;
}

// One chart in one rotation at one scale: its cell profile.
struct Footprint {
    glm::dvec2 offset;          // local texel = rotate90(uv, r) * s + offset
    int width = 0, height = 0;  // cells
    std::vector<int> bottom, top; // per column, dilated; bottom > top: empty column
};

using Edges = std::vector<std::array<std::uint32_t, 2>>;

// A chart's boundary edges (used by one of its triangles): within any column slab, the chart's y extent
// is reached on its boundary, so the horizon profile needs only these.
Edges boundaryEdges(const Chart& c) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> use;
    for (const auto& L : c.local)
        for (int k = 0; k < 3; ++k) ++use[std::minmax(L[k], L[(k + 1) % 3])];
    Edges e;
    for (const auto& [k, n] : use)
        if (n == 1) e.push_back({k.first, k.second});
    return e;
}

Footprint footprint(const Chart& c, const Edges& boundary, int r, double s, int ct, int d) {
    Footprint f;
    glm::dvec2 lo(1e300), hi(-1e300);
    std::vector<glm::dvec2> q(c.uv.size());
    for (size_t i = 0; i < q.size(); ++i) q[i] = rotate90(c.uv[i], r) * s, lo = glm::min(lo, q[i]), hi = glm::max(hi, q[i]);
    f.offset = glm::dvec2(d * ct) - lo;
    for (auto& p : q) p += f.offset;
    const double eps = 1e-3;
    const int w = int(std::floor((hi.x - lo.x + d * ct + eps) / ct)) + 1;
    std::vector<int> bot(w, std::numeric_limits<int>::max()), top(w, std::numeric_limits<int>::min());
    for (const auto& E : boundary) {
        const glm::dvec2 a = q[E[0]], b = q[E[1]];
        const double x0 = std::min(a.x, b.x) - eps, x1 = std::max(a.x, b.x) + eps;
        for (int col = std::max(0, int(std::floor(x0 / ct))); col <= std::min(w - 1, int(std::floor(x1 / ct))); ++col) {
            const double sa = col * ct - eps, sb = (col + 1) * ct + eps;
            double ya, yb;
            if (!clipToSlab(a, b, sa, sb, ya, yb)) continue;
            bot[col] = std::min(bot[col], int(std::floor((std::min(ya, yb) - eps) / ct)));
            top[col] = std::max(top[col], int(std::floor((std::max(ya, yb) + eps) / ct)));
        }
    }
    f.width = w + d;
    f.bottom.assign(f.width, std::numeric_limits<int>::max());
    f.top.assign(f.width, std::numeric_limits<int>::min());
    for (int col = 0; col < w; ++col) {
        if (bot[col] > top[col]) continue;
        for (int k = std::max(0, col - d); k <= std::min(f.width - 1, col + d); ++k)
            f.bottom[k] = std::min(f.bottom[k], bot[col] - d), f.top[k] = std::max(f.top[k], top[col] + d);
    }
    for (int col = 0; col < f.width; ++col)
        if (f.bottom[col] <= f.top[col]) f.height = std::max(f.height, f.top[col] + 1);
    return f;
}

struct Placement {
    int rotation = 0, x = 0, y = 0;
    glm::dvec2 offset;
};

// Packs at scale s into a strip `grid` cells wide; returns the used height in cells.
int packStrip(const std::vector<Chart>& charts, const std::vector<Edges>& boundary, const std::vector<size_t>& order, double s, int grid,
              int ct, int d, std::vector<Placement>& out) {
    std::vector<int> sky(grid, 0);
    out.assign(charts.size(), {});
    int used = 0;
    for (size_t ci : order) {
        long long bestTop = std::numeric_limits<long long>::max(), bestWaste = 0;
        Placement best;
        for (int r = 0; r < 4; ++r) {
            const Footprint f = footprint(charts[ci], boundary[ci], r, s, ct, d);
            if (f.width > grid) continue;
            for (int x = 0; x + f.width <= grid; ++x) {
                int y = 0;
                for (int c = 0; c < f.width; ++c)
                    if (f.bottom[c] <= f.top[c]) y = std::max(y, sky[x + c] - f.bottom[c]);
                const long long top = y + f.height;
                if (top > bestTop) continue;
                long long waste = 0;
                for (int c = 0; c < f.width; ++c)
                    if (f.bottom[c] <= f.top[c]) waste += y + f.bottom[c] - sky[x + c];
                if (top < bestTop || waste < bestWaste) bestTop = top, bestWaste = waste, best = {r, x, y, f.offset};
            }
        }
        if (bestTop == std::numeric_limits<long long>::max()) return std::numeric_limits<int>::max(); // wider than the atlas
        const Footprint f = footprint(charts[ci], boundary[ci], best.rotation, s, ct, d);
        for (int c = 0; c < f.width; ++c)
            if (f.bottom[c] <= f.top[c]) sky[best.x + c] = std::max(sky[best.x + c], best.y + f.top[c] + 1);
        used = std::max(used, int(bestTop));
        out[ci] = best;
    }
    return used;
}

} // namespace

void orientToMinimalBox(Chart& chart) {
    const auto hull = convexHull(chart.uv);
    double bestArea = 1e300, bestAngle = 0;
    for (size_t i = 0; i < hull.size() && hull.size() >= 3; ++i) {
        const glm::dvec2 e = hull[(i + 1) % hull.size()] - hull[i];
        if (glm::length(e) <= 0) continue;
        const double a = std::atan2(e.y, e.x), ca = std::cos(-a), sa = std::sin(-a);
        glm::dvec2 lo(1e300), hi(-1e300);
        for (const auto& p : hull) {
            const glm::dvec2 q(ca * p.x - sa * p.y, sa * p.x + ca * p.y);
            lo = glm::min(lo, q), hi = glm::max(hi, q);
        }
        const double area = (hi.x - lo.x) * (hi.y - lo.y);
        if (area < bestArea) bestArea = area, bestAngle = a;
    }
    const double ca = std::cos(-bestAngle), sa = std::sin(-bestAngle);
    glm::dvec2 lo(1e300), hi(-1e300);
    for (auto& p : chart.uv) {
        p = {ca * p.x - sa * p.y, sa * p.x + ca * p.y};
        lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    const bool stand = hi.x - lo.x > hi.y - lo.y;
    lo = glm::dvec2(1e300);
    for (auto& p : chart.uv) {
        if (stand) p = rotate90(p, 1);
        lo = glm::min(lo, p);
    }
    for (auto& p : chart.uv) p -= lo;
}

PackGrid packGrid(int size, int paddingPx) {
    PackGrid g;
    g.ct = std::max(1, size / 1024);
    g.grid = size / g.ct;
    const int padCells = (paddingPx + g.ct - 1) / g.ct;
    g.d = (padCells + 1) / 2; // each chart dilated by d: two charts are >= 2d >= padCells cells apart
    return g;
}

Packed packToSize(const std::vector<Chart>& charts, int size, int paddingPx, bool refine) {
    Packed result;
    const PackGrid g = packGrid(size, paddingPx);
    double area = 0;
    std::vector<double> height(charts.size(), 0);
    for (size_t i = 0; i < charts.size(); ++i) {
        area += charts[i].area3d;
        for (const auto& p : charts[i].uv) height[i] = std::max(height[i], p.y);
    }
    if (!(area > 0)) return result;
    std::vector<size_t> order(charts.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return height[a] > height[b]; });

    std::vector<Edges> boundary;
    for (const auto& c : charts) boundary.push_back(boundaryEdges(c));
    // 1. Horizon packer: the largest scale it fits (secant steps, then bisection to 1 %).
    double s = std::sqrt(0.6 * double(size) * size / area), lo = 0, hi = 0;
    std::vector<Placement> place, horizon;
    for (int iter = 0; iter < 40; ++iter) {
        const int used = packStrip(charts, boundary, order, s, g.grid, g.ct, g.d, place);
        if (used <= g.grid) {
            lo = s, horizon = place;
        } else {
            hi = s;
        }
        if (lo > 0 && hi > 0) {
            if (hi / lo < 1.01) break;
            s = std::sqrt(lo * hi);
        } else if (lo > 0) {
            s *= std::clamp(std::sqrt(double(g.grid) / std::max(used, 1)), 1.01, 2.0);
        } else {
            s *= used == std::numeric_limits<int>::max() ? 0.5 : std::clamp(std::sqrt(double(g.grid) / used), 0.5, 0.99);
        }
    }
    if (lo <= 0) return result; // nothing fits (too many charts for this size and padding)
    std::vector<ChartPlacement> best(charts.size());
    for (size_t i = 0; i < charts.size(); ++i)
        best[i] = {horizon[i].rotation, glm::dvec2(double(horizon[i].x) * g.ct, double(horizon[i].y) * g.ct) + horizon[i].offset};
    double bestScale = lo;
    // 2. Bitmap packer (pack_bitmap.cpp), which nests charts: bisection between the horizon's scale and
    //    20 % above it, four steps (1.2^(1/16): 1.1 % resolution). Its success is not strictly monotonic
    //    in the scale, so this finds a good fitting scale, not necessarily the largest.
    //    Each step tries the charts by decreasing height, then (on grids up to 512 cells, where it is
    //    cheap) by decreasing area: +1 to 3 % fill on the bunny.
    std::vector<size_t> byArea = order;
    std::stable_sort(byArea.begin(), byArea.end(), [&](size_t a, size_t b) { return charts[a].area3d > charts[b].area3d; });
    std::vector<ChartPlacement> trial;
    for (double a = lo, b = lo * 1.2; refine && b / a > 1.012;) {
        const double t = std::sqrt(a * b);
        if (packBitmap(charts, order, t, g, trial) || (g.grid <= 512 && packBitmap(charts, byArea, t, g, trial))) {
            a = bestScale = t, best = trial;
        } else {
            b = t;
        }
    }
    result.scale = bestScale;
    result.fillRate = bestScale * bestScale * area / (double(size) * size);
    result.uv.resize(charts.size());
    for (size_t i = 0; i < charts.size(); ++i)
        for (const auto& q : charts[i].uv) result.uv[i].push_back((rotate90(q, best[i].rotation) * bestScale + best[i].offset) / double(size));
    return result;
}

} // namespace vitrine::pipeline::uv::detail
