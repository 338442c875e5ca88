#pragma once
// Private to the denoise stage: the two BM3D steps on padded float planes ([2] §3-4 of cbm3d.h's
// list; [3] §2). cbm3d.cpp does the conversions and the colour transform around this.
#include "vitrine/pipeline/denoise/cbm3d.h"

#include <array>
#include <atomic>
#include <vector>

namespace vitrine::pipeline::denoise::detail {

// Float planes, 8-bit scale, with a mirrored border of `pad` pixels on every side. Channel 0 is the
// one grouping is done on (Y in colour, the only channel in grey).
struct PaddedPlanes {
    int width = 0, height = 0; // the image proper
    int pad = 0;
    int stride = 0, rows = 0;  // width + 2 pad, height + 2 pad
    int channels = 0;
    std::vector<float> data;   // channels * stride * rows

    void allocate(int w, int h, int p, int c);
    float* plane(int c) { return data.data() + size_t(c) * stride * rows; }
    const float* plane(int c) const { return data.data() + size_t(c) * stride * rows; }
    // Re-fills the border by mirroring the image proper (symmetric, edge sample repeated: [3] §2.6).
    void mirrorBorder();
};

struct CoreJob {
    Cbm3dParams params;
    std::array<float, 3> sigma{}; // per channel, 8-bit units (after the colour transform)
    bool wienerStep = true;
    int threads = 0;
    ProgressFn progress;
};

// noisy (border filled) -> out (the image proper filled, border undefined). Deterministic: bands of
// reference rows are processed even-then-odd so no two concurrent bands touch the same pixels, and
// each band adds its patches in a fixed order (see cbm3d_core.cpp).
void runCbm3d(const PaddedPlanes& noisy, PaddedPlanes& out, const CoreJob& job);

} // namespace vitrine::pipeline::denoise::detail
