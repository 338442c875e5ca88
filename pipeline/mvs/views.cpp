// Input checks and the working views (docs/mvs.md, "Input"): every bad input is refused with a message
// naming the view; views above MvsSettings::maxImageSize are box-filtered down (area-weighted), their
// intrinsics scaled with them (pixel centres at integers: c' = (c + 0.5) s - 0.5).
#include "mvs_internal.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>

namespace vitrine::pipeline::mvs::detail {

namespace {

std::string viewName(const std::vector<View>& views, size_t i) {
    std::string n = "mvs: view " + std::to_string(i);
    if (!views[i].name.empty()) n += " (" + views[i].name + ")";
    return n;
}

bool finite(double v) { return std::isfinite(v); }

// Area-weighted resampling of one axis: out[j] averages in over [j*n/m, (j+1)*n/m).
std::vector<float> resampleAxis(const std::vector<float>& in, int w, int h, int outW, bool alongX) {
    const int n = alongX ? w : h, m = outW;
    const int ow = alongX ? m : w, oh = alongX ? h : m;
    std::vector<float> out(size_t(ow) * size_t(oh), 0.0f);
    const double ratio = double(n) / double(m);
    for (int j = 0; j < m; ++j) {
        const double a = j * ratio, b = (j + 1) * ratio;
        for (int k = int(std::floor(a)); k < std::min(n, int(std::ceil(b))); ++k) {
            const float wgt = float((std::min(b, double(k + 1)) - std::max(a, double(k))) / ratio);
            if (wgt <= 0) continue;
            if (alongX)
                for (int y = 0; y < h; ++y) out[size_t(y) * size_t(ow) + size_t(j)] += wgt * in[size_t(y) * size_t(w) + size_t(k)];
            else
                for (int x = 0; x < w; ++x) out[size_t(j) * size_t(ow) + size_t(x)] += wgt * in[size_t(k) * size_t(w) + size_t(x)];
        }
    }
    return out;
}

} // namespace

Result<void> validateInput(const std::vector<View>& views, const std::vector<std::vector<SourceView>>& sources, const MvsSettings& s) {
    if (views.empty()) return makeError("mvs: no views");
    if (sources.size() != views.size())
        return makeError("mvs: " + std::to_string(views.size()) + " views but " + std::to_string(sources.size()) + " source lists");
    // Settings.
    if (s.windowRadius < 1 || s.windowStep < 1 || (2 * s.windowRadius) % s.windowStep != 0)
        return makeError("mvs: settings: windowRadius must be >= 1 and 2*windowRadius a multiple of windowStep");
    const int axis = 2 * s.windowRadius / s.windowStep + 1;
    if (axis * axis > kMaxSamples)
        return makeError("mvs: settings: the window has " + std::to_string(axis * axis) + " samples, more than " +
                         std::to_string(kMaxSamples) + " (raise windowStep or lower windowRadius)");
    if (!(s.sigmaColor > 0) || !(s.sigmaSpatial > 0)) return makeError("mvs: settings: sigmaColor and sigmaSpatial must be > 0");
    if (s.maxSourceViews < 1 || s.maxSourceViews > 64) return makeError("mvs: settings: maxSourceViews must be in [1, 64]");
    if (s.topK < 1) return makeError("mvs: settings: topK must be >= 1");
    if (s.perPixelSources != 0 && s.perPixelSources < s.topK)
        return makeError("mvs: settings: perPixelSources must be 0 (all) or >= topK");
    if (s.iterations < 1 || s.iterations > 30) return makeError("mvs: settings: iterations must be in [1, 30]");
    if (s.geometricIterations < 0 || s.geometricIterations > 30) return makeError("mvs: settings: geometricIterations must be in [0, 30]");
    if (!(s.geometricWeight >= 0) || !(s.geometricMaxError > 0)) return makeError("mvs: settings: bad geometric weight or max error");
    if (!(s.filterMaxCost > 0) || !(s.filterMaxReprojectionError > 0) || !(s.filterMaxRelativeDepthDiff > 0) ||
        !(s.filterMinTriangulationAngleDeg >= 0) || s.filterMinConsistentViews < 0 || s.filterMinRegionPixels < 0 ||
        !(s.filterRegionRelativeDepthStep > 0))
        return makeError("mvs: settings: bad filter thresholds");
    if (s.maxImageSize < 0 || (s.maxImageSize > 0 && s.maxImageSize < 32)) return makeError("mvs: settings: maxImageSize must be 0 or >= 32");
    if (s.threads < 0) return makeError("mvs: settings: threads must be >= 0");

    for (size_t i = 0; i < views.size(); ++i) {
        const View& v = views[i];
        const std::string name = viewName(views, i);
        if (v.width < 16 || v.height < 16)
            return makeError(name + ": image is " + std::to_string(v.width) + "x" + std::to_string(v.height) + ", under 16x16 px");
        if (v.image.size() != size_t(v.width) * size_t(v.height))
            return makeError(name + ": image has " + std::to_string(v.image.size()) + " samples, width*height is " +
                             std::to_string(size_t(v.width) * size_t(v.height)));
        for (float p : v.image)
            if (!std::isfinite(p)) return makeError(name + ": image has a NaN or infinite sample");
        if (!finite(v.fx) || !finite(v.fy) || !(v.fx > 0) || !(v.fy > 0)) return makeError(name + ": focal length is not finite and positive");
        if (!finite(v.cx) || !finite(v.cy)) return makeError(name + ": principal point is not finite");
        for (double r : v.R)
            if (!finite(r)) return makeError(name + ": rotation has a NaN or infinite entry");
        for (double t : v.t)
            if (!finite(t)) return makeError(name + ": translation has a NaN or infinite entry");
        double err = 0;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
                double d = 0;
                for (int k = 0; k < 3; ++k) d += v.R[size_t(a * 3 + k)] * v.R[size_t(b * 3 + k)];
                err = std::max(err, std::abs(d - (a == b ? 1.0 : 0.0)));
            }
        const auto& R = v.R;
        const double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) + R[2] * (R[3] * R[7] - R[4] * R[6]);
        if (err > 1e-4 || det < 0) return makeError(name + ": R is not a rotation (not orthonormal with determinant +1)");
        if (!finite(v.depthMin) || !finite(v.depthMax) || !(v.depthMin > 0) || !(v.depthMax > v.depthMin))
            return makeError(name + ": depth range [" + std::to_string(v.depthMin) + ", " + std::to_string(v.depthMax) +
                             "] mm is not 0 < min < max (see depthRangesFromSparse)");
        if (sources[i].empty()) return makeError(name + ": no source views");
        std::set<int> seen;
        for (const SourceView& sv : sources[i]) {
            if (sv.view < 0 || size_t(sv.view) >= views.size())
                return makeError(name + ": source view " + std::to_string(sv.view) + " is out of range (" + std::to_string(views.size()) +
                                 " views)");
            if (size_t(sv.view) == i) return makeError(name + ": lists itself as a source view");
            if (!seen.insert(sv.view).second) return makeError(name + ": source view " + std::to_string(sv.view) + " listed twice");
            if (!finite(sv.score)) return makeError(name + ": source view " + std::to_string(sv.view) + " has a non-finite score");
        }
    }
    return {};
}

WorkView makeWorkView(const View& v, const std::vector<SourceView>& sources, const MvsSettings& s) {
    WorkView w;
    const int longest = std::max(v.width, v.height);
    w.width = v.width;
    w.height = v.height;
    w.image = v.image;
    double sx = 1, sy = 1;
    if (s.maxImageSize > 0 && longest > s.maxImageSize) {
        const double scale = double(s.maxImageSize) / double(longest);
        w.width = std::max(16, int(std::lround(v.width * scale)));
        w.height = std::max(16, int(std::lround(v.height * scale)));
        w.image = resampleAxis(resampleAxis(v.image, v.width, v.height, w.width, true), w.width, v.height, w.height, false);
        sx = double(w.width) / v.width;
        sy = double(w.height) / v.height;
    }
    w.fx = float(v.fx * sx);
    w.fy = float(v.fy * sy);
    w.cx = float((v.cx + 0.5) * sx - 0.5);
    w.cy = float((v.cy + 0.5) * sy - 0.5);
    w.R = v.R;
    w.t = v.t;
    w.depthMin = float(v.depthMin);
    w.depthMax = float(v.depthMax);
    std::vector<SourceView> sorted = sources;
    std::stable_sort(sorted.begin(), sorted.end(), [](const SourceView& a, const SourceView& b) { return a.score > b.score; });
    for (size_t k = 0; k < sorted.size() && int(k) < s.maxSourceViews; ++k) w.sources.push_back(sorted[k].view);
    return w;
}

Pair makePair(const WorkView& ref, const WorkView& src, int srcIndex) {
    // X_src = R_s R_r^T (X_ref - t_r) + t_s, in double before rounding to float.
    Pair p;
    p.src = &src;
    p.srcIndex = srcIndex;
    double rot[9];
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            double d = 0;
            for (int k = 0; k < 3; ++k) d += src.R[size_t(a * 3 + k)] * ref.R[size_t(b * 3 + k)];
            rot[a * 3 + b] = d;
        }
    double trans[3];
    for (int a = 0; a < 3; ++a) {
        double d = src.t[size_t(a)];
        for (int b = 0; b < 3; ++b) d -= rot[a * 3 + b] * ref.t[size_t(b)];
        trans[a] = d;
    }
    for (int k = 0; k < 9; ++k) p.rot.m[size_t(k)] = float(rot[k]);
    p.trans = {float(trans[0]), float(trans[1]), float(trans[2])};
    // Source centre in the reference frame: rot^T (-trans).
    double c[3];
    for (int a = 0; a < 3; ++a) c[a] = -(rot[0 * 3 + a] * trans[0] + rot[1 * 3 + a] * trans[1] + rot[2 * 3 + a] * trans[2]);
    p.srcCentreInRef = {float(c[0]), float(c[1]), float(c[2])};
    return p;
}

void PlaneMap::allocate(int w, int h) {
    width = w;
    height = h;
    const size_t n = size_t(w) * size_t(h);
    depth.assign(n, 0.0f);
    nx.assign(n, 0.0f);
    ny.assign(n, 0.0f);
    nz.assign(n, -1.0f);
    cost.assign(n, kMaxCost);
    sources.assign(n, kAllSources);
}

} // namespace vitrine::pipeline::mvs::detail
