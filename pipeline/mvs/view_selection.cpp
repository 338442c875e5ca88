// Source views and depth ranges from the sparse reconstruction (docs/mvs.md, "View selection"). A pair
// of views is scored by the sparse points both observe, each weighted by its triangulation angle
// (min(1, (angle / good)^2), after Goesele et al. 2007, "Multi-View Stereo for Community Photo
// Collections", ICCV, §4.1, whose weight also favours wide angles); pairs that barely triangulate
// (median angle under the minimum) are dropped, as COLMAP's patch-match configuration does [3] §4.1.
#include "vitrine/pipeline/mvs/patch_match.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace vitrine::pipeline::mvs {

namespace {

using Vec = std::array<double, 3>;

Vec centre(const View& v) {
    // C = -R^T t
    Vec c{};
    for (int a = 0; a < 3; ++a) c[size_t(a)] = -(v.R[size_t(a)] * v.t[0] + v.R[size_t(3 + a)] * v.t[1] + v.R[size_t(6 + a)] * v.t[2]);
    return c;
}

Result<void> checkPoints(const std::vector<View>& views, const std::vector<SparsePoint>& points) {
    for (size_t i = 0; i < views.size(); ++i) {
        for (double r : views[i].R)
            if (!std::isfinite(r)) return makeError("mvs: view " + std::to_string(i) + ": rotation has a NaN or infinite entry");
        for (double t : views[i].t)
            if (!std::isfinite(t)) return makeError("mvs: view " + std::to_string(i) + ": translation has a NaN or infinite entry");
    }
    for (size_t p = 0; p < points.size(); ++p) {
        for (double c : points[p].position)
            if (!std::isfinite(c)) return makeError("mvs: sparse point " + std::to_string(p) + ": position is not finite");
        for (int v : points[p].views)
            if (v < 0 || size_t(v) >= views.size())
                return makeError("mvs: sparse point " + std::to_string(p) + ": view " + std::to_string(v) + " out of range (" +
                                 std::to_string(views.size()) + " views)");
    }
    return {};
}

} // namespace

Result<std::vector<std::vector<SourceView>>> selectSourceViews(const std::vector<View>& views, const std::vector<SparsePoint>& points,
                                                               const ViewSelectionSettings& settings) {
    if (auto ok = checkPoints(views, points); !ok) return ok.error();
    if (settings.maxSourceViews < 1) return makeError("mvs: view selection: maxSourceViews must be >= 1");
    std::vector<Vec> centres;
    for (const View& v : views) centres.push_back(centre(v));
    struct PairStats {
        double score = 0;
        std::vector<float> angles;
    };
    std::map<std::pair<int, int>, PairStats> pairs; // (a, b) with a < b
    const double good = settings.goodTriangulationAngleDeg * M_PI / 180.0;
    for (const SparsePoint& p : points) {
        std::vector<int> vs = p.views;
        std::sort(vs.begin(), vs.end());
        vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
        for (size_t i = 0; i < vs.size(); ++i)
            for (size_t j = i + 1; j < vs.size(); ++j) {
                const Vec& a = centres[size_t(vs[i])];
                const Vec& b = centres[size_t(vs[j])];
                double da[3], db[3], la = 0, lb = 0, d = 0;
                for (int k = 0; k < 3; ++k) {
                    da[k] = a[size_t(k)] - p.position[size_t(k)];
                    db[k] = b[size_t(k)] - p.position[size_t(k)];
                    la += da[k] * da[k];
                    lb += db[k] * db[k];
                    d += da[k] * db[k];
                }
                if (la <= 0 || lb <= 0) continue;
                const double angle = std::acos(std::clamp(d / std::sqrt(la * lb), -1.0, 1.0));
                PairStats& st = pairs[{vs[i], vs[j]}];
                st.score += std::min(1.0, (angle / good) * (angle / good));
                st.angles.push_back(float(angle));
            }
    }
    std::vector<std::vector<SourceView>> out(views.size());
    const float minAngle = float(settings.minTriangulationAngleDeg * M_PI / 180.0);
    for (auto& [key, st] : pairs) {
        if (double(st.angles.size()) < settings.minSharedPoints) continue;
        auto mid = st.angles.begin() + std::ptrdiff_t(st.angles.size() / 2);
        std::nth_element(st.angles.begin(), mid, st.angles.end());
        if (*mid < minAngle) continue;
        out[size_t(key.first)].push_back({key.second, st.score});
        out[size_t(key.second)].push_back({key.first, st.score});
    }
    for (auto& list : out) {
        std::stable_sort(list.begin(), list.end(), [](const SourceView& a, const SourceView& b) {
            return a.score != b.score ? a.score > b.score : a.view < b.view;
        });
        if (list.size() > size_t(settings.maxSourceViews)) list.resize(size_t(settings.maxSourceViews));
    }
    return out;
}

Result<void> depthRangesFromSparse(std::vector<View>& views, const std::vector<SparsePoint>& points, double margin) {
    if (auto ok = checkPoints(views, points); !ok) return ok.error();
    if (!(margin >= 0 && margin < 1)) return makeError("mvs: depth ranges: margin must be in [0, 1)");
    std::vector<std::vector<double>> depths(views.size());
    for (const SparsePoint& p : points)
        for (int vi : p.views) {
            const View& v = views[size_t(vi)];
            const double z = v.R[6] * p.position[0] + v.R[7] * p.position[1] + v.R[8] * p.position[2] + v.t[2];
            if (z > 0) depths[size_t(vi)].push_back(z);
        }
    for (size_t i = 0; i < views.size(); ++i) {
        std::vector<double>& z = depths[i];
        if (z.empty()) return makeError("mvs: view " + std::to_string(i) + (views[i].name.empty() ? "" : " (" + views[i].name + ")") +
                                        ": observes no sparse point in front of it, so it has no depth range");
        std::sort(z.begin(), z.end());
        const double lo = z[size_t(std::floor(0.01 * double(z.size() - 1)))];
        const double hi = z[size_t(std::ceil(0.99 * double(z.size() - 1)))];
        views[i].depthMin = lo * (1.0 - margin);
        views[i].depthMax = std::max(hi * (1.0 + margin), views[i].depthMin * 1.01);
    }
    return {};
}

} // namespace vitrine::pipeline::mvs
