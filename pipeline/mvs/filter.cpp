// Filtering of the final depth map (docs/mvs.md, "Filtering"), after [3] §4.4 and COLMAP's
// geometric-stage filter: a pixel stays when its photometric cost is low, enough sources agree with it
// (forward-backward reprojection error, relative depth difference, triangulation angle), and it is not
// part of a small 4-connected speckle of similar depths.
#include "mvs_internal.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::mvs::detail {

namespace {

// Invalidates the 4-connected regions (neighbours differing by less than `step` relative depth) of
// fewer than minPixels pixels. Sequential flood fill in scan order: deterministic.
void removeSpeckles(std::vector<float>& depth, int w, int h, int minPixels, float step) {
    std::vector<int> label(depth.size(), -1);
    std::vector<size_t> stack, region;
    for (size_t seed = 0; seed < depth.size(); ++seed) {
        if (!(depth[seed] > 0) || label[seed] >= 0) continue;
        region.clear();
        stack.assign(1, seed);
        label[seed] = 1;
        while (!stack.empty()) {
            const size_t p = stack.back();
            stack.pop_back();
            region.push_back(p);
            const int x = int(p % size_t(w)), y = int(p / size_t(w));
            const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
            for (int k = 0; k < 4; ++k) {
                if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
                const size_t q = size_t(ny[k]) * size_t(w) + size_t(nx[k]);
                if (label[q] >= 0 || !(depth[q] > 0)) continue;
                if (std::abs(depth[q] - depth[p]) > step * std::min(depth[q], depth[p])) continue;
                label[q] = 1;
                stack.push_back(q);
            }
        }
        if (int(region.size()) < minPixels)
            for (size_t p : region) depth[p] = -1; // marked: removed below, and never a seed again
    }
    for (float& d : depth)
        if (d < 0) d = 0;
}

} // namespace

void filterAndOutput(const SweepJob& job, const PlaneMap& map, DepthMap& out) {
    const WorkView& v = *job.ref;
    const MvsSettings& s = *job.settings;
    const int w = v.width, h = v.height;
    out.width = w;
    out.height = h;
    out.fx = v.fx;
    out.fy = v.fy;
    out.cx = v.cx;
    out.cy = v.cy;
    out.depth.assign(size_t(w) * size_t(h), 0.0f);
    out.normal.assign(size_t(w) * size_t(h) * 3, 0.0f);
    out.cost.assign(size_t(w) * size_t(h), kMaxCost);
    const bool stages = s.keepFilterStages;
    if (stages) {
        out.unfiltered = map.depth;
        out.rejected.assign(out.depth.size(), std::uint8_t(Rejection::None));
    }
    // As with top-k: with few sources, ask at most half of them (at least one) to agree.
    const int needed = std::min<int>(s.filterMinConsistentViews, std::max<int>(1, int(job.srcDepths.size()) / 2));
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
        RefPatch patch;
        for (int y = rows.begin(); y < rows.end(); ++y)
            for (int x = 0; x < w; ++x) {
                const size_t i = size_t(y) * size_t(w) + size_t(x);
                const float depth = map.depth[i];
                if (!(depth > 0)) continue;
                makeRefPatch(v, job.window, x, y, patch);
                const V3 n = normalized(map.normal(i));
                const float cost = hypothesisCost(job, patch, x, y, depth, n, false);
                out.cost[i] = cost;
                if (cost > s.filterMaxCost) {
                    if (stages) out.rejected[i] = std::uint8_t(Rejection::Cost);
                    continue;
                }
                if (needed > 0 && consistentViews(v, job.pairs, job.srcDepths, map, x, y, s) < needed) {
                    if (stages) out.rejected[i] = std::uint8_t(Rejection::Consistency);
                    continue;
                }
                out.depth[i] = depth;
                out.normal[3 * i + 0] = n.x;
                out.normal[3 * i + 1] = n.y;
                out.normal[3 * i + 2] = n.z;
            }
    });
    const int minRegion = s.filterMinRegionPixels > 0 ? s.filterMinRegionPixels : std::max(16, w * h / 1000);
    std::vector<float> beforeSpeckles;
    if (stages) beforeSpeckles = out.depth;
    removeSpeckles(out.depth, w, h, minRegion, s.filterRegionRelativeDepthStep);
    for (size_t i = 0; i < out.depth.size(); ++i)
        if (out.depth[i] == 0) {
            if (stages && beforeSpeckles[i] > 0) out.rejected[i] = std::uint8_t(Rejection::Speckle);
            out.normal[3 * i] = out.normal[3 * i + 1] = out.normal[3 * i + 2] = 0;
            out.cost[i] = kMaxCost;
        }
}

} // namespace vitrine::pipeline::mvs::detail
