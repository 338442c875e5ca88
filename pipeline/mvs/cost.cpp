// Matching cost of a plane hypothesis (docs/mvs.md, "Cost"): bilateral-weighted NCC [3] §4.2 over a
// strided window [1] §3.1, the source patch sampled through the plane-induced homography
// H = K_s (R + t n^T / d) K_r^-1 of the plane n . X = d (Hartley & Zisserman, 2nd ed., §13.1).
#include "mvs_internal.h"

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::mvs::detail {

float WorkView::sample(float u, float v) const {
    u = std::clamp(u, 0.0f, float(width - 1));
    v = std::clamp(v, 0.0f, float(height - 1));
    const int x0 = std::min(int(u), width - 2), y0 = std::min(int(v), height - 2);
    const float fu = u - float(x0), fv = v - float(y0);
    const float* p = image.data() + size_t(y0) * size_t(width) + size_t(x0);
    const float top = p[0] + fu * (p[1] - p[0]);
    const float bottom = p[width] + fu * (p[width + 1] - p[width]);
    return top + fv * (bottom - top);
}

Window makeWindow(const MvsSettings& s) {
    Window w;
    // Offsets -r, -r+step, ..., symmetric about the centre: r = 5, step 2 -> -5 -3 -1 1 3 5 [1].
    std::vector<float> axis;
    for (int o = -s.windowRadius; o <= s.windowRadius; o += s.windowStep) axis.push_back(float(o));
    const float shift = 0.5f * (axis.front() + axis.back());
    for (float& a : axis) a -= shift;
    const float spatialScale = 1.0f / (2.0f * s.sigmaSpatial * s.sigmaSpatial);
    for (float oy : axis)
        for (float ox : axis) {
            const int i = w.count++;
            w.ox[size_t(i)] = ox;
            w.oy[size_t(i)] = oy;
            w.spatial[size_t(i)] = std::exp(-(ox * ox + oy * oy) * spatialScale);
        }
    w.colourScale = 1.0f / (2.0f * s.sigmaColor * s.sigmaColor);
    return w;
}

void makeRefPatch(const WorkView& ref, const Window& win, int x, int y, RefPatch& out) {
    // The offsets are whole pixels; sample() clamps them to the image at the borders.
    const float centre = ref.image[size_t(y) * size_t(ref.width) + size_t(x)];
    float sw = 0;
    for (int i = 0; i < win.count; ++i) {
        const float r = ref.sample(float(x) + win.ox[size_t(i)], float(y) + win.oy[size_t(i)]);
        const float d = r - centre;
        const float w = win.spatial[size_t(i)] * std::exp(-d * d * win.colourScale);
        out.r[size_t(i)] = r;
        out.w[size_t(i)] = w;
        sw += w;
    }
    const float inv = 1.0f / sw;
    float mean = 0, sq = 0;
    for (int i = 0; i < win.count; ++i) {
        out.w[size_t(i)] *= inv;
        mean += out.w[size_t(i)] * out.r[size_t(i)];
        sq += out.w[size_t(i)] * out.r[size_t(i)] * out.r[size_t(i)];
    }
    out.mean = mean;
    out.var = std::max(0.0f, sq - mean * mean);
}

float pairCost(const WorkView& ref, const Pair& pair, const Window& win, const RefPatch& patch, int x, int y, float depth, V3 n) {
    constexpr float kMinVar = 1e-6f; // std 0.001 of the [0,1] range: a flat patch has no NCC
    if (patch.var < kMinVar) return kMaxCost;
    const WorkView& src = *pair.src;
    const V3 ray = ref.ray(float(x), float(y));
    const float d = depth * dot(n, ray); // plane n . X = d, d < 0 for a plane facing the camera
    if (!(d < 0)) return kMaxCost;
    // A = R + t n^T / d maps ref-frame points of the plane to source-frame points.
    const float invD = 1.0f / d;
    const auto& R = pair.rot.m;
    const float tx = pair.trans.x * invD, ty = pair.trans.y * invD, tz = pair.trans.z * invD;
    const float a[9] = {R[0] + tx * n.x, R[1] + tx * n.y, R[2] + tx * n.z, R[3] + ty * n.x, R[4] + ty * n.y,
                        R[5] + ty * n.z, R[6] + tz * n.x, R[7] + tz * n.y, R[8] + tz * n.z};
    // H = K_s A K_r^-1; h(q) = H (qx, qy, 1) is affine in q: h = hc + ox * H.col0 + oy * H.col1.
    const float ifx = 1.0f / ref.fx, ify = 1.0f / ref.fy;
    const float kx[3] = {ifx, 0, 0}, ky[3] = {0, ify, 0};
    float c0[3], c1[3], cc[3]; // columns of A K_r^-1 for x, y, and its product with the centre
    for (int r = 0; r < 3; ++r) {
        c0[r] = a[r * 3 + 0] * kx[0];
        c1[r] = a[r * 3 + 1] * ky[1];
        cc[r] = a[r * 3 + 0] * ray.x + a[r * 3 + 1] * ray.y + a[r * 3 + 2];
    }
    auto toSrc = [&](const float* c, float* h) {
        h[0] = src.fx * c[0] + src.cx * c[2];
        h[1] = src.fy * c[1] + src.cy * c[2];
        h[2] = c[2];
    };
    float H0[3], H1[3], Hc[3];
    toSrc(c0, H0);
    toSrc(c1, H1);
    toSrc(cc, Hc);
    if (!(Hc[2] > 0)) return kMaxCost;
    const float uc = Hc[0] / Hc[2], vc = Hc[1] / Hc[2];
    if (!(uc >= 0 && vc >= 0 && uc <= float(src.width - 1) && vc <= float(src.height - 1))) return kMaxCost;

    // Coordinates first (a loop the compiler vectorises), then the gather, then the weighted sums.
    const int count = win.count;
    alignas(32) float us[kMaxSamples], vs[kMaxSamples], ss[kMaxSamples];
    for (int i = 0; i < count; ++i) {
        const float hx = Hc[0] + win.ox[size_t(i)] * H0[0] + win.oy[size_t(i)] * H1[0];
        const float hy = Hc[1] + win.ox[size_t(i)] * H0[1] + win.oy[size_t(i)] * H1[1];
        const float hz = Hc[2] + win.ox[size_t(i)] * H0[2] + win.oy[size_t(i)] * H1[2];
        const float iz = 1.0f / std::max(hz, 1e-6f);
        us[i] = hx * iz;
        vs[i] = hy * iz;
    }
    for (int i = 0; i < count; ++i) ss[i] = src.sample(us[i], vs[i]);
    float ms = 0, mss = 0, mrs = 0;
    for (int i = 0; i < count; ++i) {
        const float w = patch.w[size_t(i)], s = ss[i];
        ms += w * s;
        mss += w * s * s;
        mrs += w * s * patch.r[size_t(i)];
    }
    const float varS = mss - ms * ms;
    if (varS < kMinVar) return kMaxCost;
    const float ncc = (mrs - patch.mean * ms) / std::sqrt(patch.var * varS);
    return 1.0f - std::clamp(ncc, -1.0f, 1.0f);
}

float topKMean(float* costs, int n, int k) {
    k = std::clamp(k, 1, n);
    std::partial_sort(costs, costs + k, costs + n);
    float sum = 0;
    for (int i = 0; i < k; ++i) sum += costs[i];
    return sum / float(k);
}

} // namespace vitrine::pipeline::mvs::detail
