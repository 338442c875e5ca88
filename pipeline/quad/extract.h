#pragma once
// Mesh extraction from the position field (IM15 §6), private to pipeline/quad.
#include "hierarchy.h"

#include <cstdint>
#include <vector>

namespace vitrine::pipeline::quad::detail {

struct ExtractedGraph {
    std::vector<glm::dvec3> positions, normals;   // one per output vertex (area-weighted mean of o and n)
    std::vector<std::uint8_t> boundary;           // 1 when the vertex gathers an input boundary vertex
    std::vector<std::vector<std::uint32_t>> faces; // cycles of the rotation system, counter-clockwise
    size_t removedVertices = 0;                   // dangling and valence-2 vertices removed
};

// level: the finest level with q and o solved for lattice spacing h. boundary: per level vertex,
// 1 on the input's boundary. Every cycle has >= 3 distinct vertices; a cycle that visited a vertex
// twice is split there (the two-vertex pieces, dangling edges, are dropped).
ExtractedGraph extractGraph(const Level& level, double h, const std::vector<std::uint8_t>& boundary);

} // namespace vitrine::pipeline::quad::detail
