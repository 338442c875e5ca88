// Red-black PatchMatch sweeps (docs/mvs.md, "Search"). Each half-sweep updates the pixels of one colour
// of the checkerboard from pixels of the other colour only [1] §3.2, so the rows run in parallel and
// the result does not depend on the schedule. Candidates come from ACMH's adaptive checkerboard
// sampling [2] §3.1: in each of 4 V-shaped near regions and 4 far strips the neighbour of lowest cost
// is taken, and its plane is carried to this pixel. Refinement [1] §3.3, [2] §3.1 then tries random
// and perturbed depths and normals in combination, the perturbation halving every sweep.
#include "mvs_internal.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::mvs::detail {

namespace {

// The 8 regions of [2]'s adaptive checkerboard sampling for the +x direction; the others are its
// rotations. Every offset has an odd Manhattan length, so it lies on the other colour.
struct Offset {
    int dx, dy;
};
constexpr Offset kNearV[] = {{1, 0}, {2, -1}, {2, 1}, {3, -2}, {3, 2}, {4, -3}, {4, 3}};
constexpr Offset kFarStrip[] = {{5, 0}, {7, 0}, {9, 0}, {11, 0}, {13, 0}, {15, 0}, {17, 0}, {19, 0}, {21, 0}, {23, 0}, {25, 0}};

Offset rotate(Offset o, int quarter) {
    switch (quarter) {
    case 0: return o;
    case 1: return {-o.dy, o.dx};
    case 2: return {-o.dx, -o.dy};
    default: return {o.dy, -o.dx};
    }
}

V3 randomNormal(PixelRng& rng, V3 ray) {
    const float z = rng.symmetric(), phi = 6.2831853f * rng.uniform();
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    V3 n{r * std::cos(phi), r * std::sin(phi), z};
    if (dot(n, ray) > 0) n = -1.0f * n; // face the camera
    return n;
}

float randomDepth(PixelRng& rng, const WorkView& v) {
    // Uniform in inverse depth, i.e. in disparity, as [1] samples it.
    const float lo = 1.0f / v.depthMax, hi = 1.0f / v.depthMin;
    return 1.0f / (lo + rng.uniform() * (hi - lo));
}

bool usable(const WorkView& v, float depth, V3 n, V3 ray) {
    // A plane seen edge-on (|cos| < 0.05, 87 deg) has a degenerate homography.
    return depth >= v.depthMin && depth <= v.depthMax && dot(n, ray) < -0.05f * std::sqrt(dot(ray, ray));
}

} // namespace

float hypothesisCost(const SweepJob& job, const RefPatch& patch, int x, int y, float depth, V3 n, bool geometric, std::uint64_t mask,
                     float* perSource) {
    const MvsSettings& s = *job.settings;
    float costs[64];
    const int count = std::min<int>(int(job.pairs.size()), 64);
    const bool geo = geometric && !job.srcDepths.empty();
    const V3 X = depth * job.ref->ray(float(x), float(y));
    int scored = 0;
    for (int k = 0; k < count; ++k) {
        if (!(mask >> k & 1)) continue;
        float c = pairCost(*job.ref, job.pairs[size_t(k)], job.window, patch, x, y, depth, n);
        if (geo)
            c += s.geometricWeight *
                 reprojectionError(*job.ref, job.pairs[size_t(k)], *job.srcDepths[size_t(k)], X, float(x), float(y), s.geometricMaxError);
        if (perSource) perSource[k] = c;
        costs[scored++] = c;
    }
    if (scored == 0) return kMaxCost;
    // With few sources, a point is often seen by only some of them: at most half (rounded up) count.
    return topKMean(costs, scored, std::min(s.topK, (count + 1) / 2));
}

std::uint64_t bestSources(const float* perSource, int count, int m) {
    // The m lowest costs; ties go to the lower index (the better-scored source), deterministically.
    int order[64];
    for (int k = 0; k < count; ++k) order[k] = k;
    std::stable_sort(order, order + count, [&](int a, int b) { return perSource[a] < perSource[b]; });
    std::uint64_t mask = 0;
    for (int k = 0; k < std::min(m, count); ++k) mask |= std::uint64_t(1) << order[k];
    return mask;
}

void randomInitialise(const SweepJob& job, PlaneMap& map) {
    const WorkView& v = *job.ref;
    tbb::parallel_for(tbb::blocked_range<int>(0, v.height), [&](const tbb::blocked_range<int>& rows) {
        for (int y = rows.begin(); y < rows.end(); ++y)
            for (int x = 0; x < v.width; ++x) {
                const size_t i = size_t(y) * size_t(v.width) + size_t(x);
                PixelRng rng(job.settings->seed, job.viewIndex, i, -1);
                const V3 n = randomNormal(rng, v.ray(float(x), float(y)));
                map.depth[i] = randomDepth(rng, v);
                map.nx[i] = n.x;
                map.ny[i] = n.y;
                map.nz[i] = n.z;
            }
    });
}

void computeCosts(const SweepJob& job, PlaneMap& map, bool geometric) {
    const WorkView& v = *job.ref;
    tbb::parallel_for(tbb::blocked_range<int>(0, v.height), [&](const tbb::blocked_range<int>& rows) {
        RefPatch patch;
        for (int y = rows.begin(); y < rows.end(); ++y)
            for (int x = 0; x < v.width; ++x) {
                const size_t i = size_t(y) * size_t(v.width) + size_t(x);
                makeRefPatch(v, job.window, x, y, patch);
                float perSource[64];
                map.cost[i] = hypothesisCost(job, patch, x, y, map.depth[i], map.normal(i), geometric, kAllSources, perSource);
                map.sources[i] = bestSources(perSource, int(job.pairs.size()), job.settings->perPixelSources);
            }
    });
}

void sweep(const SweepJob& job, PlaneMap& map, int sweepIndex, bool geometric) {
    const WorkView& v = *job.ref;
    const int w = v.width, h = v.height;
    const float scale = std::ldexp(1.0f, -sweepIndex); // halves every sweep [1] §3.3
    const float invRange = 1.0f / v.depthMin - 1.0f / v.depthMax;
    // Per-pixel source subsets (docs/mvs.md, "Per-pixel sources"): from the second sweep on, with more
    // sources than perPixelSources, the hypotheses are scored on the sources that were best for the
    // pixel's plane; when the plane moves far, it is scored on all of them again and the subset renewed.
    // The stored cost is the top-k over the pixel's subset (over all sources in the first sweep).
    const int nPairs = int(job.pairs.size());
    const int m = job.settings->perPixelSources;
    const bool subsets = m > 0 && nPairs > m;
    const bool useSubsets = subsets && sweepIndex >= 1;
    for (int colour = 0; colour < 2; ++colour) {
        tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
            RefPatch patch;
            for (int y = rows.begin(); y < rows.end(); ++y)
                for (int x = (y + colour) & 1; x < w; x += 2) {
                    const size_t i = size_t(y) * size_t(w) + size_t(x);
                    makeRefPatch(v, job.window, x, y, patch);
                    const V3 ray = v.ray(float(x), float(y));
                    float bestCost = map.cost[i], bestDepth = map.depth[i];
                    V3 bestN = map.normal(i);
                    const std::uint64_t mask = useSubsets ? map.sources[i] : kAllSources;
                    float perSource[64], bestPerSource[64];
                    bool changed = false;
                    auto consider = [&](float depth, V3 n) {
                        if (!usable(v, depth, n, ray)) return;
                        const float c = hypothesisCost(job, patch, x, y, depth, n, geometric, mask, perSource);
                        if (c < bestCost) {
                            bestCost = c;
                            bestDepth = depth;
                            bestN = n;
                            changed = true;
                            if (subsets && !useSubsets) std::copy(perSource, perSource + nPairs, bestPerSource);
                        }
                    };
                    // Propagation: the lowest-cost neighbour of each region, its plane carried to this ray.
                    for (int quarter = 0; quarter < 4; ++quarter)
                        for (int region = 0; region < 2; ++region) {
                            const Offset* offs = region == 0 ? kNearV : kFarStrip;
                            const int count = region == 0 ? int(std::size(kNearV)) : int(std::size(kFarStrip));
                            size_t pick = size_t(-1);
                            int px = 0, py = 0;
                            float pickCost = kMaxCost * 2; // any finite cost wins
                            for (int k = 0; k < count; ++k) {
                                const Offset o = rotate(offs[k], quarter);
                                const int qx = x + o.dx, qy = y + o.dy;
                                if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                                const size_t q = size_t(qy) * size_t(w) + size_t(qx);
                                if (map.cost[q] < pickCost) {
                                    pickCost = map.cost[q];
                                    pick = q;
                                    px = qx;
                                    py = qy;
                                }
                            }
                            if (pick == size_t(-1)) continue;
                            const V3 nq = map.normal(pick);
                            const float denom = dot(nq, ray);
                            if (!(denom < 0)) continue;
                            const float depth = dot(nq, map.depth[pick] * v.ray(float(px), float(py))) / denom;
                            consider(depth, nq);
                        }
                    // Refinement: random and perturbed depth and normal, in the combinations of [2].
                    PixelRng rng(job.settings->seed, job.viewIndex, i, sweepIndex);
                    const float curDepth = bestDepth;
                    const V3 curN = bestN;
                    const float randD = randomDepth(rng, v);
                    const V3 randN = randomNormal(rng, ray);
                    auto perturbDepth = [&](float amount) {
                        const float inv = 1.0f / curDepth + rng.symmetric() * amount * 0.25f * invRange;
                        return inv > 0 ? 1.0f / inv : -1.0f;
                    };
                    auto perturbNormal = [&](float amount) {
                        V3 n = normalized(curN + (0.5f * amount) * V3{rng.symmetric(), rng.symmetric(), rng.symmetric()});
                        return dot(n, ray) < 0 ? n : curN;
                    };
                    const float pertD = perturbDepth(scale), fineD = perturbDepth(0.1f * scale);
                    const V3 pertN = perturbNormal(scale), fineN = perturbNormal(0.1f * scale);
                    consider(randD, curN);
                    consider(curDepth, randN);
                    consider(randD, randN);
                    consider(pertD, curN);
                    consider(curDepth, pertN);
                    consider(pertD, pertN);
                    consider(fineD, fineN);
                    // A plane that moved far (1 % in depth or 10 deg) may be seen best by other sources:
                    // score it on all and renew the subset. A small refinement step keeps the subset.
                    const bool far = changed && (std::abs(bestDepth - map.depth[i]) > 0.01f * map.depth[i] ||
                                                 dot(bestN, map.normal(i)) < 0.985f);
                    if (far && useSubsets)
                        bestCost = hypothesisCost(job, patch, x, y, bestDepth, bestN, geometric, kAllSources, bestPerSource);
                    if (changed && subsets && (far || !useSubsets)) map.sources[i] = bestSources(bestPerSource, nPairs, m);
                    map.depth[i] = bestDepth;
                    map.nx[i] = bestN.x;
                    map.ny[i] = bestN.y;
                    map.nz[i] = bestN.z;
                    map.cost[i] = bestCost;
                }
        });
    }
}

} // namespace vitrine::pipeline::mvs::detail
