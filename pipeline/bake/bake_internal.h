#pragma once
// Internal pieces of the baker (pipeline/bake/*.cpp); not a public interface.
#include "vitrine/asset.h"
#include "vitrine/pipeline/bake/bake.h"
#include "vitrine/pipeline/bake/master_rays.h"
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/result.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace vitrine::pipeline::bake::detail {

// A float image: w * h texels of c interleaved channels.
struct FloatImage {
    int w = 0, h = 0, c = 0;
    std::vector<float> v;
    FloatImage() = default;
    FloatImage(int w_, int h_, int c_) : w(w_), h(h_), c(c_), v(size_t(w_) * h_ * c_, 0.0f) {}
    float* at(int x, int y) { return v.data() + (size_t(y) * w + x) * c; }
    const float* at(int x, int y) const { return v.data() + (size_t(y) * w + x) * c; }
};

// raster.cpp: which derived triangle covers each texel centre of a res x res grid, with the barycentric
// weights of its second and third vertex. tri = -1: no triangle. uv (0,0) is the top-left texel's corner.
struct TexelHit {
    std::int32_t tri = -1;
    float b1 = 0, b2 = 0;
};
// overlaps (optional): centres strictly inside a second triangle (UV overlaps; shared edges do not count).
std::vector<TexelHit> rasterise(const std::vector<glm::vec2>& uv, const std::vector<std::uint32_t>& indices,
                                int res, std::size_t* overlaps = nullptr);

// rays.cpp: Embree 3 queries against the master (the public interface: vitrine/pipeline/bake/master_rays.h).
using bake::MasterRays;
using bake::RayHit;

// maps.cpp: the level-0 texel values before dilation, in channels kR..kAlphaSq, and the coverage.
enum Channel { kR = 0, kG, kB, kNx, kNy, kNz, kHeight, kOcclusion, kAlphaSq, kChannels };
struct Level0 {
    FloatImage texels;                 // size x size x kChannels
    std::vector<std::uint8_t> covered; // 1 where at least one supersample hit the master
    BakeReport report;
};
// tangents: one per triangle corner (indices order), xyz + handedness w.
Level0 bakeLevel0(const master::TriMesh& master, const MasterRays& rays, const asset::Primitive& derived,
                  const std::vector<glm::vec4>& tangents, const BakeSettings& settings,
                  const ProgressFn& progress);

// dilate.cpp: fills every texel with covered == 0: `rings` passes of 8-neighbour averaging around the
// covered texels, then push-pull (nearest parent of a 2x2 averaged pyramid) for the rest; `fallback`
// (one value per channel) when nothing is covered. Returns each texel's state. Precondition: c <= kChannels.
std::vector<TexelState> dilate(FloatImage& image, const std::vector<std::uint8_t>& covered, int rings,
                               const std::vector<float>& fallback);

// mips.cpp helpers shared with maps.cpp.
FloatImage boxDownsample(const FloatImage& src);

} // namespace vitrine::pipeline::bake::detail
