// Island padding (docs/bake.md, "Dilation"): `rings` passes of neighbour fill (each empty texel next to a
// filled one takes the average of its filled 8-neighbours; a pass reads only texels filled before it), so
// that bilinear taps and the first mip levels near a seam see island values; then push-pull (Gortler et al.
// 1996, "The Lumigraph" §3.3: a pyramid of 2x2 averages of the filled texels, pulled back down by nearest
// parent) gives every remaining texel a defined value.
#include "bake_internal.h"

namespace vitrine::pipeline::bake::detail {

std::vector<TexelState> dilate(FloatImage& img, const std::vector<std::uint8_t>& covered, int rings,
                               const std::vector<float>& fallback) {
    const int w = img.w, h = img.h, c = img.c;
    std::vector<TexelState> state(size_t(w) * h, TexelState::Empty);
    size_t filled = 0;
    for (size_t i = 0; i < state.size(); ++i)
        if (covered[i]) state[i] = TexelState::Covered, ++filled;
    if (filled == 0) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int k = 0; k < c; ++k)
                    img.at(x, y)[k] = fallback[size_t(k)];
        std::fill(state.begin(), state.end(), TexelState::PushPull);
        return state;
    }

    std::vector<size_t> next;
    std::vector<float> values;
    for (int ring = 0; ring < rings && filled < state.size(); ++ring) {
        next.clear();
        values.clear();
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                if (state[size_t(y) * w + x] != TexelState::Empty) continue;
                float sum[kChannels] = {};
                int n = 0;
                for (int dy = -1; dy <= 1; ++dy) {
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int X = x + dx, Y = y + dy;
                        if (X < 0 || Y < 0 || X >= w || Y >= h ||
                            state[size_t(Y) * w + X] == TexelState::Empty)
                            continue;
                        const float* v = img.at(X, Y);
                        for (int k = 0; k < c; ++k)
                            sum[k] += v[k];
                        ++n;
                    }
                }
                if (n == 0) continue;
                next.push_back(size_t(y) * w + x);
                for (int k = 0; k < c; ++k)
                    values.push_back(sum[k] / float(n));
            }
        }
        for (size_t i = 0; i < next.size(); ++i) {
            std::copy_n(values.begin() + std::ptrdiff_t(i * c), c,
                        img.v.begin() + std::ptrdiff_t(next[i] * c));
            state[next[i]] = TexelState::Dilated;
        }
        filled += next.size();
    }
    if (filled == state.size()) return state;

    // Push: a pyramid of averages over filled texels (weight 1 when any child is filled).
    struct Level {
        FloatImage img;
        std::vector<std::uint8_t> ok;
    };
    std::vector<Level> pyr;
    Level base{img, std::vector<std::uint8_t>(state.size())};
    for (size_t i = 0; i < state.size(); ++i)
        base.ok[i] = state[i] != TexelState::Empty;
    pyr.push_back(std::move(base));
    while (pyr.back().img.w > 1 || pyr.back().img.h > 1) {
        const Level& src = pyr.back();
        const int W = std::max(1, (src.img.w + 1) / 2), H = std::max(1, (src.img.h + 1) / 2);
        Level dst{FloatImage(W, H, c), std::vector<std::uint8_t>(size_t(W) * H, 0)};
        for (int y = 0; y < H; ++y) {
            for (int x = 0; x < W; ++x) {
                int n = 0;
                float* out = dst.img.at(x, y);
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        const int X = 2 * x + dx, Y = 2 * y + dy;
                        if (X >= src.img.w || Y >= src.img.h || !src.ok[size_t(Y) * src.img.w + X]) continue;
                        const float* v = src.img.at(X, Y);
                        for (int k = 0; k < c; ++k)
                            out[k] += v[k];
                        ++n;
                    }
                if (n == 0) continue;
                for (int k = 0; k < c; ++k)
                    out[k] /= float(n);
                dst.ok[size_t(y) * W + x] = 1;
            }
        }
        pyr.push_back(std::move(dst));
    }
    // Pull: every empty texel takes its parent's value, from the coarsest level down.
    for (size_t l = pyr.size() - 1; l-- > 0;) {
        Level& dst = pyr[l];
        const Level& src = pyr[l + 1];
        for (int y = 0; y < dst.img.h; ++y)
            for (int x = 0; x < dst.img.w; ++x) {
                if (dst.ok[size_t(y) * dst.img.w + x]) continue;
                std::copy_n(src.img.at(x / 2, y / 2), c, dst.img.at(x, y));
                dst.ok[size_t(y) * dst.img.w + x] = 1;
            }
    }
    img = std::move(pyr[0].img);
    for (auto& s : state)
        if (s == TexelState::Empty) s = TexelState::PushPull;
    return state;
}

} // namespace vitrine::pipeline::bake::detail
