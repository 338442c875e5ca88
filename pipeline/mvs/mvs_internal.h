#pragma once
// Internal types of the PatchMatch stereo (pipeline/mvs): the working views, the per-pixel plane
// hypotheses, the counter-based random numbers and the pieces each .cpp provides. docs/mvs.md.
#include "vitrine/pipeline/mvs/patch_match.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vitrine::pipeline::mvs::detail {

inline constexpr float kMaxCost = 2.0f; // 1 - NCC for NCC = -1; also "no usable source"

struct V3 {
    float x = 0, y = 0, z = 0;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(float s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 normalized(V3 a) {
    const float l = std::sqrt(dot(a, a));
    return l > 0 ? (1.0f / l) * a : V3{0, 0, -1};
}
// Row-major 3x3.
struct M3 {
    std::array<float, 9> m{1, 0, 0, 0, 1, 0, 0, 0, 1};
    V3 operator*(V3 v) const {
        return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z, m[6] * v.x + m[7] * v.y + m[8] * v.z};
    }
    V3 transposeTimes(V3 v) const {
        return {m[0] * v.x + m[3] * v.y + m[6] * v.z, m[1] * v.x + m[4] * v.y + m[7] * v.z, m[2] * v.x + m[5] * v.y + m[8] * v.z};
    }
};

// A view at its working resolution (box-filtered down when above MvsSettings::maxImageSize).
struct WorkView {
    int width = 0, height = 0;
    float fx = 0, fy = 0, cx = 0, cy = 0;
    std::array<double, 9> R{};
    std::array<double, 3> t{};
    std::vector<float> image; // row-major grey
    float depthMin = 0, depthMax = 0;
    std::vector<int> sources; // the best maxSourceViews, best first

    V3 ray(float x, float y) const { return {(x - cx) / fx, (y - cy) / fy, 1.0f}; }
    float sample(float u, float v) const; // bilinear, coordinates clamped to the image
};

// Reference-to-source geometry: X_src = rot * X_ref + trans (camera frames, mm).
struct Pair {
    const WorkView* src = nullptr;
    int srcIndex = -1;
    M3 rot;
    V3 trans;
    V3 srcCentreInRef; // the source camera's centre in the reference frame, for triangulation angles
};
Pair makePair(const WorkView& ref, const WorkView& src, int srcIndex);

// Per-pixel hypotheses of one view: a plane through the point at `depth` along the pixel's ray, with
// normal n in the camera frame (planar arrays, contiguous).
struct PlaneMap {
    int width = 0, height = 0;
    std::vector<float> depth, nx, ny, nz, cost;
    std::vector<std::uint64_t> sources; // per pixel, the sources its hypotheses are scored on (propagation.cpp)
    void allocate(int w, int h);
    V3 normal(size_t i) const { return {nx[i], ny[i], nz[i]}; }
};

// Counter-based random numbers (splitmix64 finaliser): the stream of a pixel depends only on the seed,
// the view, the pixel and the sweep, so the result does not depend on thread scheduling.
class PixelRng {
public:
    PixelRng(std::uint64_t seed, int view, std::size_t pixel, int sweep)
        : m_state(mix(seed ^ mix(std::uint64_t(view) + 0x51ed27f3ULL) ^ mix(std::uint64_t(pixel) * 0x9e3779b97f4a7c15ULL + 1) ^
                      mix(std::uint64_t(std::uint32_t(sweep)) + 0xabcdef12345ULL))) {}
    std::uint64_t next() { return mix(m_state += 0x9e3779b97f4a7c15ULL); }
    float uniform() { return float(next() >> 40) * (1.0f / 16777216.0f); } // [0,1)
    float symmetric() { return 2.0f * uniform() - 1.0f; }                    // [-1,1)

private:
    static std::uint64_t mix(std::uint64_t z) {
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    std::uint64_t m_state;
};

// --- cost.cpp -------------------------------------------------------------------------------------
// The window offsets and spatial weights of the settings; at most kMaxSamples samples, a multiple of
// 4 (padded with zero weights).
inline constexpr int kMaxSamples = 64;
struct Window {
    int count = 0;
    std::array<float, kMaxSamples> ox{}, oy{}, spatial{}; // offsets (px) and exp(-d^2 / 2 sigma_s^2)
    float colourScale = 0;                                 // 1 / (2 sigma_c^2)
};
Window makeWindow(const MvsSettings& s);

// The reference side of the bilateral NCC at one pixel: grey levels and normalised weights.
struct RefPatch {
    std::array<float, kMaxSamples> r{}, w{};
    float mean = 0, var = 0;
};
void makeRefPatch(const WorkView& ref, const Window& win, int x, int y, RefPatch& out);

// 1 - NCC (bilateral weights) of the reference patch at (x,y) against `pair`'s source through the
// homography of the plane (depth, n); kMaxCost when the centre leaves the source or a patch is flat.
float pairCost(const WorkView& ref, const Pair& pair, const Window& win, const RefPatch& patch, int x, int y, float depth, V3 n);

// Mean of the k smallest of costs[0..n).
float topKMean(float* costs, int n, int k);

// --- geometric.cpp --------------------------------------------------------------------------------
// Forward-backward reprojection error (px) of the reference point X (ref frame) through the source's
// depth map `srcDepth`; `maxError` when it leaves the source or meets no depth there.
float reprojectionError(const WorkView& ref, const Pair& pair, const std::vector<float>& srcDepth, V3 X, float px, float py,
                        float maxError);
// Number of sources (with depth maps) that agree with the reference depth map at pixel i.
int consistentViews(const WorkView& ref, const std::vector<Pair>& pairs, const std::vector<const std::vector<float>*>& srcDepths,
                    const PlaneMap& map, int x, int y, const MvsSettings& s);

// --- propagation.cpp ------------------------------------------------------------------------------
// What a sweep needs about the reference view.
struct SweepJob {
    const WorkView* ref = nullptr;
    int viewIndex = 0;
    std::vector<Pair> pairs;
    std::vector<const std::vector<float>*> srcDepths; // geometric stage: the sources' depth maps; else empty
    Window window;
    const MvsSettings* settings = nullptr;
};
// The cost of hypothesis (depth, n) at (x,y): top-k mean over the sources of the photometric cost, plus
// the weighted, truncated reprojection error in the geometric stage. Only the sources whose bit is set
// in `mask` (bit k = job.pairs[k]) are scored; their costs go to perSource[k] when it is given.
inline constexpr std::uint64_t kAllSources = ~std::uint64_t(0);
float hypothesisCost(const SweepJob& job, const RefPatch& patch, int x, int y, float depth, V3 n, bool geometric,
                     std::uint64_t mask = kAllSources, float* perSource = nullptr);
// The bits of the m sources of lowest cost.
std::uint64_t bestSources(const float* perSource, int count, int m);
void randomInitialise(const SweepJob& job, PlaneMap& map);
// Recomputes every pixel's cost (at the start of a stage, whose cost function differs).
void computeCosts(const SweepJob& job, PlaneMap& map, bool geometric);
// One red-black sweep: propagation from the adaptive checkerboard neighbourhood [2], then random
// refinement at a scale that halves each sweep [1]. `sweep` numbers the sweeps of the view.
void sweep(const SweepJob& job, PlaneMap& map, int sweep, bool geometric);

// --- filter.cpp -----------------------------------------------------------------------------------
// Removes pixels with a high cost, too few agreeing sources, and small regions; writes the output.
void filterAndOutput(const SweepJob& job, const PlaneMap& map, DepthMap& out);

// --- views.cpp ------------------------------------------------------------------------------------
Result<void> validateInput(const std::vector<View>& views, const std::vector<std::vector<SourceView>>& sources, const MvsSettings& s);
WorkView makeWorkView(const View& v, const std::vector<SourceView>& sources, const MvsSettings& s);

} // namespace vitrine::pipeline::mvs::detail
