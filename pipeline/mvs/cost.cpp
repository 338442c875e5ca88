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
    // Offsets -r, -r+step, ..., symmetric about the centre (validateInput asks
    // 2r to be a multiple of the step), whole pixels: r = 5, step 2 -> -5 -3 -1 1 3 5 [1].
    std::vector<float> axis;
    for (int o = -s.windowRadius; o <= s.windowRadius; o += s.windowStep) axis.push_back(float(o));
    const float spatialScale = 1.0f / (2.0f * s.sigmaSpatial * s.sigmaSpatial);
    for (float oy : axis)
        for (float ox : axis) {
            const int i = w.count++;
            w.ox[size_t(i)] = ox;
            w.oy[size_t(i)] = oy;
            w.spatial[size_t(i)] = std::exp(-(ox * ox + oy * oy) * spatialScale);
        }
    // Padded to a multiple of 4 with zero-weight samples at the centre, for the 4-lane sums.
    while (w.count % 4) {
        const int i = w.count++;
        w.ox[size_t(i)] = w.oy[size_t(i)] = w.spatial[size_t(i)] = 0;
    }
    w.colourScale = 1.0f / (2.0f * s.sigmaColor * s.sigmaColor);
    return w;
}

void makeRefPatch(const WorkView& ref, const Window& win, int x, int y, RefPatch& out) {
    // The offsets are whole pixels (makeWindow), clamped to the image at the borders.
    const float centre = ref.image[size_t(y) * size_t(ref.width) + size_t(x)];
    float sw = 0;
    for (int i = 0; i < win.count; ++i) {
        const int qx = std::clamp(x + int(win.ox[size_t(i)]), 0, ref.width - 1), qy = std::clamp(y + int(win.oy[size_t(i)]), 0, ref.height - 1);
        const float r = ref.image[size_t(qy) * size_t(ref.width) + size_t(qx)];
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

    // Coordinates and bilinear weights first (a loop without branches, which the compiler
    // vectorises), then the gather of the four neighbours, then the weighted sums. The window's image
    // is convex (hz > 0 at its corners), so when its corners are inside the source, every sample is,
    // and only windows at the border take the clamped path.
    const int count = win.count;
    const float maxU = float(src.width - 1), maxV = float(src.height - 1);
    const int lastX = src.width - 2, lastY = src.height - 2;
    alignas(32) float fus[kMaxSamples], fvs[kMaxSamples], ss[kMaxSamples];
    alignas(32) int xs[kMaxSamples], ys[kMaxSamples];
    bool inside = true;
    {
        const float r = win.ox[0]; // the window is square: corners at (+-r, +-r)
        for (int c = 0; c < 4; ++c) {
            const float ox = c & 1 ? -r : r, oy = c & 2 ? -r : r;
            const float hz = Hc[2] + ox * H0[2] + oy * H1[2];
            if (!(hz > 0)) return kMaxCost;
            const float u = (Hc[0] + ox * H0[0] + oy * H1[0]) / hz, v = (Hc[1] + ox * H0[1] + oy * H1[1]) / hz;
            // A margin of 0.01 px keeps float rounding of the inner samples inside [0, side - 1).
            inside = inside && u >= 0.01f && v >= 0.01f && u < float(lastX) + 0.99f && v < float(lastY) + 0.99f;
        }
    }
    if (inside) {
        for (int i = 0; i < count; ++i) {
            const float hx = Hc[0] + win.ox[size_t(i)] * H0[0] + win.oy[size_t(i)] * H1[0];
            const float hy = Hc[1] + win.ox[size_t(i)] * H0[1] + win.oy[size_t(i)] * H1[1];
            const float hz = Hc[2] + win.ox[size_t(i)] * H0[2] + win.oy[size_t(i)] * H1[2];
            const float iz = 1.0f / hz;
            const float u = hx * iz, v = hy * iz;
            const int x0 = int(u), y0 = int(v);
            fus[i] = u - float(x0);
            fvs[i] = v - float(y0);
            xs[i] = x0;
            ys[i] = y0;
        }
    } else {
        for (int i = 0; i < count; ++i) {
            const float hx = Hc[0] + win.ox[size_t(i)] * H0[0] + win.oy[size_t(i)] * H1[0];
            const float hy = Hc[1] + win.ox[size_t(i)] * H0[1] + win.oy[size_t(i)] * H1[1];
            const float hz = Hc[2] + win.ox[size_t(i)] * H0[2] + win.oy[size_t(i)] * H1[2];
            const float iz = 1.0f / std::max(hz, 1e-6f);
            const float u = std::min(std::max(hx * iz, 0.0f), maxU), v = std::min(std::max(hy * iz, 0.0f), maxV);
            const int x0 = std::min(int(u), lastX), y0 = std::min(int(v), lastY);
            fus[i] = u - float(x0);
            fvs[i] = v - float(y0);
            xs[i] = x0;
            ys[i] = y0;
        }
    }
    const float* img = src.image.data();
    const int stride = src.width;
    for (int i = 0; i < count; ++i) {
        const float* p = img + ptrdiff_t(ys[i]) * stride + xs[i];
        const float top = p[0] + fus[i] * (p[1] - p[0]);
        const float bottom = p[stride] + fus[i] * (p[stride + 1] - p[stride]);
        ss[i] = top + fvs[i] * (bottom - top);
    }
    // Four partial sums (count is a multiple of 4, makeWindow): a fixed summation order that the
    // compiler can still vectorise without reassociating floats.
    float ms4[4] = {0, 0, 0, 0}, mss4[4] = {0, 0, 0, 0}, mrs4[4] = {0, 0, 0, 0};
    for (int i = 0; i < count; i += 4)
        for (int l = 0; l < 4; ++l) {
            const float w = patch.w[size_t(i + l)], s = ss[i + l];
            ms4[l] += w * s;
            mss4[l] += w * s * s;
            mrs4[l] += w * s * patch.r[size_t(i + l)];
        }
    const float ms = (ms4[0] + ms4[1]) + (ms4[2] + ms4[3]);
    const float mss = (mss4[0] + mss4[1]) + (mss4[2] + mss4[3]);
    const float mrs = (mrs4[0] + mrs4[1]) + (mrs4[2] + mrs4[3]);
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
