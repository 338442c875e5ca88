// The two steps of BM3D on padded float planes. References are to the list in cbm3d.h:
// [2] Dabov et al. 2007 (TIP), [3] Lebrun 2012 (IPOL). Equation numbers are [3]'s.
//
// Step 1 (hard thresholding, [3] §2.3): for every reference patch on a grid of step p, gather the
// patches of the noisy Y plane within the search window whose mean squared distance to it is under
// tau (Eq. 1), keep the N closest (a power of two), transform the group (2D DCT of each patch, then a
// 1D Walsh-Hadamard transform along the group), zero the coefficients under lambda3d * sigma, invert,
// and add every patch back with weight 1 / (sigma^2 N_nonzero) times a Kaiser window (Eqs. 2-4).
// Step 2 (Wiener, [3] §2.4): the same grouping done on the basic estimate; the Wiener shrinkage
// |B|^2 / (|B|^2 + sigma^2) of the basic group's 3D spectrum applied to the noisy group's (Eq. 6),
// weight 1 / (sigma^2 ||W||^2) (Eq. 7).
// Colour ([1]): the grouping found on channel 0 (Y) is used for every channel; each channel is
// filtered with its own sigma and its own weight.
#include "cbm3d_core.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

namespace vitrine::pipeline::denoise::detail {

void PaddedPlanes::allocate(int w, int h, int p, int c) {
    width = w;
    height = h;
    pad = p;
    stride = w + 2 * p;
    rows = h + 2 * p;
    channels = c;
    data.assign(size_t(c) * stride * rows, 0.0f);
}

static int mirrorIndex(int i, int n) {
    // Symmetric extension with period 2n: ... 1 0 | 0 1 ... n-1 | n-1 n-2 ...
    const int period = 2 * n;
    i %= period;
    if (i < 0) i += period;
    return i < n ? i : period - 1 - i;
}

void PaddedPlanes::mirrorBorder() {
    for (int c = 0; c < channels; ++c) {
        float* p = plane(c);
        for (int y = pad; y < pad + height; ++y) {
            float* row = p + size_t(y) * stride;
            for (int x = 0; x < pad; ++x) row[x] = row[pad + mirrorIndex(x - pad, width)];
            for (int x = pad + width; x < stride; ++x) row[x] = row[pad + mirrorIndex(x - pad, width)];
        }
        for (int y = 0; y < rows; ++y) {
            if (y >= pad && y < pad + height) continue;
            const int src = pad + mirrorIndex(y - pad, height);
            std::copy_n(p + size_t(src) * stride, stride, p + size_t(y) * stride);
        }
    }
}

namespace {

constexpr int kMaxGroup = 32;
constexpr int kMaxChannels = 3;

// Reference positions along one axis ([3] §2.6): pad, pad + p, ..., always including the last patch
// that fits (pad + n - k), so every pixel is covered by at least one reference patch.
std::vector<int> referencePositions(int n, int k, int p, int pad) {
    std::vector<int> out;
    for (int i = 0; i <= n - k; i += p) out.push_back(pad + i);
    if (out.empty() || out.back() != pad + n - k) out.push_back(pad + n - k);
    return out;
}

// The 2D patch transform X = F P F^T and its inverse P = B X B^T (B = F^-1), with F either the
// orthonormal DCT-II or the 3-level bior1.5 wavelet transform (Dabov's step-1 choice, [2] §6 and [3]
// §3; periodic extension, the 1D multi-level transform applied to rows and columns), and the 2D
// Kaiser window.
template <int K> struct Tables {
    float fwd[K * K];  // F[u * K + x]
    float fwdT[K * K]; // F[x * K + u]
    float inv[K * K];  // B[x * K + u]
    float invT[K * K]; // B[u * K + x]
    float kaiser[K * K];

    Tables(double beta, bool wavelet) {
        double f[K][K];
        if (wavelet && K == 8) biorMatrix(f);
        else
            for (int u = 0; u < K; ++u)
                for (int x = 0; x < K; ++x) {
                    const double a = u == 0 ? std::sqrt(1.0 / K) : std::sqrt(2.0 / K);
                    f[u][x] = a * std::cos(std::numbers::pi * (2 * x + 1) * u / (2.0 * K));
                }
        double b[K][K];
        invert(f, b);
        for (int u = 0; u < K; ++u)
            for (int x = 0; x < K; ++x) {
                fwd[u * K + x] = float(f[u][x]);
                fwdT[x * K + u] = float(f[u][x]);
                inv[x * K + u] = float(b[x][u]);
                invT[u * K + x] = float(b[x][u]);
            }
        // Kaiser window w(n) = I0(beta sqrt(1 - (2n/(K-1) - 1)^2)) / I0(beta) ([2] §4.2), separable.
        auto i0 = [](double x) {
            double sum = 1, term = 1;
            for (int m = 1; m < 40; ++m) {
                term *= (x / (2 * m)) * (x / (2 * m));
                sum += term;
            }
            return sum;
        };
        double w[K];
        for (int n = 0; n < K; ++n) {
            const double r = 2.0 * n / (K - 1) - 1.0;
            w[n] = i0(beta * std::sqrt(std::max(0.0, 1 - r * r))) / i0(beta);
        }
        for (int y = 0; y < K; ++y)
            for (int x = 0; x < K; ++x) kaiser[y * K + x] = float(w[y] * w[x]);
    }

    // bior1.5 analysis filters (Cohen-Daubechies-Feauveau spline, 1 vanishing moment for synthesis,
    // 5 for analysis): the low-pass is the Haar average corrected by the neighbouring pairs, the
    // high-pass the Haar difference. Applied to unit vectors, level by level on the low band.
    static void biorMatrix(double (&f)[K][K]) {
        const double a = std::sqrt(0.5), bb = 0.121533978016438, c = 0.016572815184060;
        const double lo[10] = {c, -c, -bb, bb, a, a, bb, -bb, -c, c};
        const double hi[10] = {0, 0, 0, 0, -a, a, 0, 0, 0, 0};
        for (int e = 0; e < K; ++e) {
            double v[K] = {};
            v[e] = 1;
            for (int n = K; n >= 2; n /= 2) {
                double t[K];
                for (int i = 0; i < n / 2; ++i) {
                    double sl = 0, sh = 0;
                    for (int k = 0; k < 10; ++k) {
                        const int j = ((2 * i + 5 - k) % n + n) % n;
                        sl += lo[k] * v[j];
                        sh += hi[k] * v[j];
                    }
                    t[i] = sl;
                    t[n / 2 + i] = sh;
                }
                std::copy_n(t, n, v);
            }
            for (int u = 0; u < K; ++u) f[u][e] = v[u];
        }
    }

    // Gauss-Jordan with partial pivoting (the matrices are small and well conditioned).
    static void invert(const double (&m)[K][K], double (&out)[K][K]) {
        double a[K][2 * K];
        for (int i = 0; i < K; ++i)
            for (int j = 0; j < 2 * K; ++j) a[i][j] = j < K ? m[i][j] : (j - K == i ? 1.0 : 0.0);
        for (int col = 0; col < K; ++col) {
            int piv = col;
            for (int r = col + 1; r < K; ++r)
                if (std::abs(a[r][col]) > std::abs(a[piv][col])) piv = r;
            for (int j = 0; j < 2 * K; ++j) std::swap(a[col][j], a[piv][j]);
            const double d = a[col][col];
            for (int j = 0; j < 2 * K; ++j) a[col][j] /= d;
            for (int r = 0; r < K; ++r) {
                if (r == col) continue;
                const double fct = a[r][col];
                for (int j = 0; j < 2 * K; ++j) a[r][j] -= fct * a[col][j];
            }
        }
        for (int i = 0; i < K; ++i)
            for (int j = 0; j < K; ++j) out[i][j] = a[i][K + j];
    }
};

// Forward 2D transform of the K x K patch at src (row stride `stride`) into dst (K*K, row-major in
// (u, v)). Both passes are sums of scaled rows so that the compiler vectorises them over v.
template <int K> [[gnu::always_inline]] inline void dctForward(const Tables<K>& t, const float* src, int stride, float* dst) {
    float tmp[K * K];
    for (int y = 0; y < K; ++y) { // tmp[y][v] = sum_x P[y][x] F[v][x]
        float acc[K] = {};
        const float* row = src + size_t(y) * stride;
        for (int x = 0; x < K; ++x) {
            const float px = row[x];
            const float* ft = t.fwdT + x * K;
            for (int v = 0; v < K; ++v) acc[v] += px * ft[v];
        }
        std::copy_n(acc, K, tmp + y * K);
    }
    for (int u = 0; u < K; ++u) { // dst[u][v] = sum_y F[u][y] tmp[y][v]
        float acc[K] = {};
        for (int y = 0; y < K; ++y) {
            const float c = t.fwd[u * K + y];
            for (int v = 0; v < K; ++v) acc[v] += c * tmp[y * K + v];
        }
        std::copy_n(acc, K, dst + u * K);
    }
}

// Inverse: P = B X B^T, into dst (K*K, row-major).
template <int K> [[gnu::always_inline]] inline void dctInverse(const Tables<K>& t, const float* src, float* dst) {
    float tmp[K * K];
    for (int y = 0; y < K; ++y) { // tmp[y][v] = sum_u B[y][u] X[u][v]
        float acc[K] = {};
        for (int u = 0; u < K; ++u) {
            const float c = t.inv[y * K + u];
            for (int v = 0; v < K; ++v) acc[v] += c * src[u * K + v];
        }
        std::copy_n(acc, K, tmp + y * K);
    }
    for (int y = 0; y < K; ++y) { // dst[y][x] = sum_v tmp[y][v] B[x][v]
        float acc[K] = {};
        for (int v = 0; v < K; ++v) {
            const float c = tmp[y * K + v];
            const float* br = t.invT + v * K;
            for (int x = 0; x < K; ++x) acc[x] += c * br[x];
        }
        std::copy_n(acc, K, dst + y * K);
    }
}

// Orthonormal Walsh-Hadamard transform along the group: n patches of m coefficients each, in place,
// n a power of two. Self-inverse.
[[gnu::always_inline]] inline void hadamard(float* g, int n, int m) {
    for (int h = 1; h < n; h *= 2)
        for (int i = 0; i < n; i += 2 * h)
            for (int j = i; j < i + h; ++j) {
                float* a = g + size_t(j) * m;
                float* b = g + size_t(j + h) * m;
                for (int q = 0; q < m; ++q) {
                    const float s = a[q], d = b[q];
                    a[q] = s + d;
                    b[q] = s - d;
                }
            }
    if (n > 1) {
        const float scale = 1.0f / std::sqrt(float(n));
        for (int q = 0; q < n * m; ++q) g[q] *= scale;
    }
}

template <int K> [[gnu::always_inline]] inline float patchDistance(const float* a, const float* b, int stride) {
    float acc[K] = {};
    for (int y = 0; y < K; ++y) {
        for (int x = 0; x < K; ++x) {
            const float d = a[x] - b[x];
            acc[x] += d * d;
        }
        a += stride;
        b += stride;
    }
    float s = 0;
    for (int x = 0; x < K; ++x) s += acc[x];
    return s;
}

// 8-float vectors (GCC vector extensions): one 8-pixel patch row, one ymm register with AVX2, two
// xmm registers on the baseline. The K = 8 kernels below are written with them because GCC does not
// vectorise the generic loops above well (fully unrolled 8-trip loops end up mostly scalar).
using V8 = float __attribute__((vector_size(32)));
[[gnu::always_inline]] inline V8 load8(const float* p) {
    V8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
[[gnu::always_inline]] inline void store8(float* p, V8 v) { std::memcpy(p, &v, sizeof v); }
[[gnu::always_inline]] inline float sum8(V8 v) { return ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7])); }

template <> [[gnu::always_inline]] inline float patchDistance<8>(const float* a, const float* b, int stride) {
    V8 acc = {};
    for (int y = 0; y < 8; ++y) {
        const V8 d = load8(a + size_t(y) * stride) - load8(b + size_t(y) * stride);
        acc += d * d;
    }
    return sum8(acc);
}

template <> [[gnu::always_inline]] inline void dctForward<8>(const Tables<8>& t, const float* src, int stride, float* dst) {
    V8 ft[8], tmp[8];
    for (int x = 0; x < 8; ++x) ft[x] = load8(t.fwdT + x * 8);
    for (int y = 0; y < 8; ++y) {
        const float* row = src + size_t(y) * stride;
        V8 acc = row[0] * ft[0];
        for (int x = 1; x < 8; ++x) acc += row[x] * ft[x];
        tmp[y] = acc;
    }
    for (int u = 0; u < 8; ++u) {
        const float* f = t.fwd + u * 8;
        V8 acc = f[0] * tmp[0];
        for (int y = 1; y < 8; ++y) acc += f[y] * tmp[y];
        store8(dst + u * 8, acc);
    }
}

template <> [[gnu::always_inline]] inline void dctInverse<8>(const Tables<8>& t, const float* src, float* dst) {
    V8 x[8], tmp[8], bt[8];
    for (int u = 0; u < 8; ++u) x[u] = load8(src + u * 8);
    for (int v = 0; v < 8; ++v) bt[v] = load8(t.invT + v * 8);
    for (int y = 0; y < 8; ++y) {
        const float* b = t.inv + y * 8;
        V8 acc = b[0] * x[0];
        for (int u = 1; u < 8; ++u) acc += b[u] * x[u];
        tmp[y] = acc;
    }
    for (int y = 0; y < 8; ++y) {
        V8 acc = tmp[y][0] * bt[0];
        for (int v = 1; v < 8; ++v) acc += tmp[y][v] * bt[v];
        store8(dst + y * 8, acc);
    }
}

// K = 12 (the high profile): rows of three 4-float vectors.
using V4 = float __attribute__((vector_size(16)));
[[gnu::always_inline]] inline V4 load4(const float* p) {
    V4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
[[gnu::always_inline]] inline void store4(float* p, V4 v) { std::memcpy(p, &v, sizeof v); }

template <> [[gnu::always_inline]] inline float patchDistance<12>(const float* a, const float* b, int stride) {
    V4 acc = {};
    for (int y = 0; y < 12; ++y) {
        const float* ra = a + size_t(y) * stride;
        const float* rb = b + size_t(y) * stride;
        for (int j = 0; j < 12; j += 4) {
            const V4 d = load4(ra + j) - load4(rb + j);
            acc += d * d;
        }
    }
    return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

template <> [[gnu::always_inline]] inline void dctForward<12>(const Tables<12>& t, const float* src, int stride, float* dst) {
    V4 tmp[12][3];
    for (int y = 0; y < 12; ++y) {
        const float* row = src + size_t(y) * stride;
        V4 acc[3] = {};
        for (int x = 0; x < 12; ++x)
            for (int j = 0; j < 3; ++j) acc[j] += row[x] * load4(t.fwdT + x * 12 + 4 * j);
        for (int j = 0; j < 3; ++j) tmp[y][j] = acc[j];
    }
    for (int u = 0; u < 12; ++u) {
        const float* f = t.fwd + u * 12;
        V4 acc[3] = {};
        for (int y = 0; y < 12; ++y)
            for (int j = 0; j < 3; ++j) acc[j] += f[y] * tmp[y][j];
        for (int j = 0; j < 3; ++j) store4(dst + u * 12 + 4 * j, acc[j]);
    }
}

template <> [[gnu::always_inline]] inline void dctInverse<12>(const Tables<12>& t, const float* src, float* dst) {
    V4 tmp[12][3];
    for (int y = 0; y < 12; ++y) {
        const float* b = t.inv + y * 12;
        V4 acc[3] = {};
        for (int u = 0; u < 12; ++u)
            for (int j = 0; j < 3; ++j) acc[j] += b[u] * load4(src + u * 12 + 4 * j);
        for (int j = 0; j < 3; ++j) tmp[y][j] = acc[j];
    }
    for (int y = 0; y < 12; ++y) {
        V4 acc[3] = {};
        for (int v = 0; v < 12; ++v) {
            const float c = tmp[y][v / 4][v % 4];
            for (int j = 0; j < 3; ++j) acc[j] += c * load4(t.invT + v * 12 + 4 * j);
        }
        for (int j = 0; j < 3; ++j) store4(dst + y * 12 + 4 * j, acc[j]);
    }
}

struct Candidate {
    float distance;
    int offset; // index into the padded plane
};

struct Scratch {
    std::vector<Candidate> candidates;
    std::vector<int> group;                          // plane offsets of the group's patches
    std::vector<float> spectrum;                     // channels * kMaxGroup * K*K
    std::vector<float> guide;                        // the basic estimate's spectrum (step 2)
    std::vector<float> patch;                        // one inverse-transformed patch
};

// Block matching on plane Y ([3] Eq. 1): the reference first, then up to maxGroup - 1 others of
// distance < tau, closest first (ties broken by position, so the result never depends on threads),
// the count rounded down to a power of two ([3] §2.3).
template <int K>
[[gnu::always_inline]] inline int matchGroup(const float* y, int stride, int ref, int radius, float tau, int maxGroup, Scratch& s) {
    const float tauSum = tau * K * K; // compare sums, not means
    s.candidates.clear();
    const float* r = y + ref;
    for (int dy = -radius; dy <= radius; ++dy) {
        const int rowOffset = ref + dy * stride;
        for (int dx = -radius; dx <= radius; ++dx) {
            if (dx == 0 && dy == 0) continue;
            const int o = rowOffset + dx;
            const float d = patchDistance<K>(r, y + o, stride);
            if (d < tauSum) s.candidates.push_back({d, o});
        }
    }
    const auto less = [](const Candidate& a, const Candidate& b) {
        return a.distance < b.distance || (a.distance == b.distance && a.offset < b.offset);
    };
    const size_t keep = std::min(s.candidates.size(), size_t(maxGroup - 1));
    std::partial_sort(s.candidates.begin(), s.candidates.begin() + keep, s.candidates.end(), less);
    int n = 1;
    while (n * 2 <= int(keep) + 1) n *= 2;
    s.group.resize(n);
    s.group[0] = ref;
    for (int i = 1; i < n; ++i) s.group[i] = s.candidates[i - 1].offset;
    return n;
}

// Aggregation buffers: numerator and denominator per channel, padded like the input.
struct Accumulator {
    PaddedPlanes num, den;
};

template <int K> class Stepper {
public:
    Stepper(const PaddedPlanes& noisy, const PaddedPlanes* basic, Accumulator& acc, const CoreJob& job,
            const Cbm3dStepParams& sp)
        : m_noisy(noisy), m_basic(basic), m_acc(acc), m_job(job), m_sp(sp), m_tables(job.params.kaiserBeta, basic == nullptr && job.params.waveletStep1) {}

    // All reference patches of one row y (padded coordinates), left to right.
    [[gnu::always_inline]] void row(int y, const std::vector<int>& xs, Scratch& s) const {
        constexpr int K2 = K * K;
        const int stride = m_noisy.stride;
        const int channels = m_noisy.channels;
        s.spectrum.resize(size_t(channels) * kMaxGroup * K2);
        s.guide.resize(size_t(channels) * kMaxGroup * K2);
        s.patch.resize(K2);
        const float* matchPlane = m_basic ? m_basic->plane(0) : m_noisy.plane(0);
        for (int x : xs) {
            const int ref = y * stride + x;
            const int n = matchGroup<K>(matchPlane, stride, ref, m_sp.searchRadius, m_sp.tauMatch, m_sp.maxGroup, s);
            for (int c = 0; c < channels; ++c) {
                const float sigma = m_job.sigma[c];
                float* g = s.spectrum.data() + size_t(c) * kMaxGroup * K2;
                const float* src = m_noisy.plane(c);
                for (int i = 0; i < n; ++i) dctForward<K>(m_tables, src + s.group[i], stride, g + i * K2);
                hadamard(g, n, K2);
                float weight;
                if (!m_basic) {
                    // Hard thresholding ([3] Eq. 2) and the weight of Eq. 3.
                    const float threshold = m_job.params.lambda3d * sigma;
                    // n * K2 is a multiple of 8 (K2 = 64 or 144).
                    using I8 = int __attribute__((vector_size(32)));
                    I8 kept = {};
                    const V8 thr8 = V8{} + threshold;
                    for (int q = 0; q < n * K2; q += 8) {
                        const V8 v = load8(g + q);
                        const I8 keep = (v >= thr8) | (v <= -thr8);
                        store8(g + q, keep ? v : V8{});
                        kept -= keep; // true is -1
                    }
                    int nonZero = 0;
                    for (int l = 0; l < 8; ++l) nonZero += kept[l];
                    weight = nonZero > 0 ? 1.0f / (sigma * sigma * float(nonZero)) : 1.0f;
                } else {
                    // Empirical Wiener shrinkage ([3] Eq. 6) and the weight of Eq. 7.
                    float* b = s.guide.data() + size_t(c) * kMaxGroup * K2;
                    const float* bsrc = m_basic->plane(c);
                    for (int i = 0; i < n; ++i) dctForward<K>(m_tables, bsrc + s.group[i], stride, b + i * K2);
                    hadamard(b, n, K2);
                    const float s2 = sigma * sigma;
                    V8 norm8 = {};
                    const V8 s2v = V8{} + s2;
                    for (int q = 0; q < n * K2; q += 8) {
                        const V8 bq = load8(b + q);
                        const V8 b2 = bq * bq;
                        const V8 w = b2 / (b2 + s2v);
                        store8(g + q, load8(g + q) * w);
                        norm8 += w * w;
                    }
                    const float norm = sum8(norm8);
                    weight = norm > 0 ? 1.0f / (s2 * norm) : 1.0f;
                }
                hadamard(g, n, K2);
                float* num = m_acc.num.plane(c);
                float* den = m_acc.den.plane(c);
                float wk[K2];
                for (int q = 0; q < K2; ++q) wk[q] = weight * m_tables.kaiser[q];
                for (int i = 0; i < n; ++i) {
                    dctInverse<K>(m_tables, g + i * K2, s.patch.data());
                    const int o = s.group[i];
                    for (int py = 0; py < K; ++py) {
                        float* nr = num + o + size_t(py) * stride;
                        float* dr = den + o + size_t(py) * stride;
                        const float* pr = s.patch.data() + py * K;
                        const float* wr = wk + py * K;
                        if constexpr (K == 8) {
                            const V8 w8 = load8(wr);
                            store8(nr, load8(nr) + w8 * load8(pr));
                            store8(dr, load8(dr) + w8);
                        } else {
                            static_assert(K % 4 == 0);
                            for (int px = 0; px < K; px += 4) {
                                const V4 w4 = load4(wr + px);
                                store4(nr + px, load4(nr + px) + w4 * load4(pr + px));
                                store4(dr + px, load4(dr + px) + w4);
                            }
                        }
                    }
                }
            }
        }
    }

private:
    const PaddedPlanes& m_noisy;
    const PaddedPlanes* m_basic;
    Accumulator& m_acc;
    const CoreJob& m_job;
    const Cbm3dStepParams& m_sp;
    Tables<K> m_tables;
};

// The same row code compiled twice: for AVX2 + FMA and for the baseline x86-64 (or any other
// target). Everything row() calls is inlined into each copy; only library calls (sorting, vector
// growth) stay shared, and those are compiled for the baseline. The choice is made once per run, so
// the output still does not depend on the thread count (it can differ in the last bits between a
// machine with FMA and one without).
template <int K> void rowGeneric(const Stepper<K>& st, int y, const std::vector<int>& xs, Scratch& s) { st.row(y, xs, s); }
#if defined(__x86_64__) && defined(__GNUC__)
template <int K>
__attribute__((target("avx2,fma"))) void rowAvx2(const Stepper<K>& st, int y, const std::vector<int>& xs, Scratch& s) {
    st.row(y, xs, s);
}
bool haveAvx2Fma() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }
#endif

template <int K> auto rowFunction() {
#if defined(__x86_64__) && defined(__GNUC__)
    if (haveAvx2Fma()) return &rowAvx2<K>;
#endif
    return &rowGeneric<K>;
}

// One step over the whole image. Reference rows are cut into bands of H rows, H > 2n + k - 2, so
// the pixels a band can write (its rows - n .. + n + k - 1) never meet those of the band after next:
// even bands run concurrently, then odd bands; within a band the order is fixed. Every pixel's sum
// is therefore formed in the same order for any number of threads.
template <int K>
void runStep(const PaddedPlanes& noisy, const PaddedPlanes* basic, PaddedPlanes& out, const CoreJob& job,
             const Cbm3dStepParams& sp, double progressBase, double progressSpan) {
    Accumulator acc;
    acc.num.allocate(noisy.width, noisy.height, noisy.pad, noisy.channels);
    acc.den.allocate(noisy.width, noisy.height, noisy.pad, noisy.channels);
    const Stepper<K> stepper(noisy, basic, acc, job, sp);
    const auto rowFn = rowFunction<K>();
    const std::vector<int> ys = referencePositions(noisy.height, K, sp.step, noisy.pad);
    const std::vector<int> xs = referencePositions(noisy.width, K, sp.step, noisy.pad);
    const int bandRows = std::max(48, 2 * sp.searchRadius + K);
    std::vector<std::vector<int>> bands;
    for (int y : ys) {
        const size_t b = size_t((y - noisy.pad) / bandRows);
        if (bands.size() <= b) bands.resize(b + 1);
        bands[b].push_back(y);
    }
    tbb::enumerable_thread_specific<Scratch> scratch;
    std::atomic<size_t> done{0};
    for (size_t phase = 0; phase < 2; ++phase) {
        std::vector<size_t> mine;
        for (size_t b = phase; b < bands.size(); b += 2) mine.push_back(b);
        tbb::parallel_for(size_t(0), mine.size(), [&](size_t i) {
            Scratch& s = scratch.local();
            for (int y : bands[mine[i]]) rowFn(stepper, y, xs, s);
            const size_t d = done.fetch_add(1) + 1;
            if (job.progress) job.progress("denoise", progressBase + progressSpan * double(d) / double(bands.size()));
        });
    }
    // out = num / den on the image proper, computed in place in num, which then becomes out (one
    // plane set less at the peak: docs/denoise.md, "Memory").
    for (int c = 0; c < noisy.channels; ++c) {
        float* num = acc.num.plane(c);
        const float* den = acc.den.plane(c);
        for (int y = noisy.pad; y < noisy.pad + noisy.height; ++y)
            for (int x = noisy.pad; x < noisy.pad + noisy.width; ++x) {
                const size_t i = size_t(y) * noisy.stride + x;
                num[i] /= den[i];
            }
    }
    out = std::move(acc.num);
}

void dispatchStep(const PaddedPlanes& noisy, const PaddedPlanes* basic, PaddedPlanes& out, const CoreJob& job,
                  const Cbm3dStepParams& sp, double base, double span) {
    if (sp.patchSize == 12) runStep<12>(noisy, basic, out, job, sp, base, span);
    else runStep<8>(noisy, basic, out, job, sp, base, span);
}

} // namespace

void runCbm3d(const PaddedPlanes& noisy, PaddedPlanes& out, const CoreJob& job) {
    static_assert(kMaxChannels == 3);
    auto body = [&] {
        if (!job.wienerStep) {
            dispatchStep(noisy, nullptr, out, job, job.params.hard, 0.0, 1.0);
            return;
        }
        PaddedPlanes basic;
        dispatchStep(noisy, nullptr, basic, job, job.params.hard, 0.0, 0.4);
        basic.mirrorBorder();
        dispatchStep(noisy, &basic, out, job, job.params.wiener, 0.4, 0.6);
    };
    if (job.threads > 0) {
        tbb::task_arena arena(job.threads);
        arena.execute(body);
    } else {
        body();
    }
}

} // namespace vitrine::pipeline::denoise::detail
