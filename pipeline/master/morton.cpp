// Morton (Z-order) ordering of points (morton.h).
#include "vitrine/pipeline/master/morton.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <utility>

namespace vitrine::pipeline::master {
namespace {

// The low 21 bits of x spread to every third bit of 63 (the classic magic-number interleave).
std::uint64_t spreadBits(std::uint64_t x) {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffull;
    x = (x | x << 16) & 0x1f0000ff0000ffull;
    x = (x | x << 8) & 0x100f00f00f00f00full;
    x = (x | x << 4) & 0x10c30c30c30c30c3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
}

} // namespace

std::vector<std::uint32_t> mortonOrder(const std::vector<glm::dvec3>& points) {
    const size_t n = points.size();
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const glm::dvec3 scale = 2097151.0 / glm::max(hi - lo, glm::dvec3(1e-300));
    std::vector<std::pair<std::uint64_t, std::uint32_t>> key(n);
    tbb::parallel_for(size_t(0), n, [&](size_t i) {
        const glm::dvec3 u = glm::clamp((points[i] - lo) * scale, glm::dvec3(0.0), glm::dvec3(2097151.0));
        key[i] = {spreadBits(std::uint64_t(u.x)) | spreadBits(std::uint64_t(u.y)) << 1 | spreadBits(std::uint64_t(u.z)) << 2, std::uint32_t(i)};
    });
    tbb::parallel_sort(key.begin(), key.end());
    std::vector<std::uint32_t> order(n);
    for (size_t k = 0; k < n; ++k) order[k] = key[k].second;
    return order;
}

} // namespace vitrine::pipeline::master
