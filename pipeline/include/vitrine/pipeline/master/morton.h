#pragma once
// Spatial ordering of points along a Morton (Z-order) curve: 21 bits per axis over the points'
// bounding box, interleaved x, y, z (Morton 1966). Mesh algorithms that visit each vertex's
// neighbours (field sweeps, collapse queues) keep those neighbours within a few cache lines when the
// vertices are numbered in this order; a scan's or a subdivision's own order scatters them.
#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace vitrine::pipeline::master {

// order[k] = the index of the point that comes k-th along the curve (ties by index: deterministic).
std::vector<std::uint32_t> mortonOrder(const std::vector<glm::dvec3>& points);

} // namespace vitrine::pipeline::master
