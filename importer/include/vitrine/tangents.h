#pragma once
// Per-vertex tangent frames for tangent-space normal maps: xyz the tangent (along +U), w the handedness
// of the bitangent (along +V in glTF's top-left UV origin, B = cross(N, T) * w).
// This is the accumulation of per-triangle UV gradients (Lengyel 2001, "Computing Tangent Space Basis
// Vectors for an Arbitrary Mesh"), Gram-Schmidt orthogonalised against each vertex normal.
// Triangles with degenerate UVs contribute nothing; vertices left without a tangent get an arbitrary
// one perpendicular to the normal.
#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace vitrine {

std::vector<glm::vec4> computeTangents(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                                       const std::vector<glm::vec2>& uvs, const std::vector<std::uint32_t>& indices);

} // namespace vitrine
