#pragma once
// Per-vertex tangent frames for tangent-space normal maps, by the MikkTSpace algorithm (Mikkelsen 2008,
// "Simulation of Wrinkled Surfaces Revisited", ch. 4 and the reference mikktspace.c it describes): the
// frames that glTF producers (Blender, Substance, xNormal) bake normal maps against, so a map baked
// elsewhere decodes exactly here and a map baked by our baker decodes exactly elsewhere.
//
// Output: xyz the unit tangent (along +U, orthogonal to the vertex normal), w = +1 or -1 with the
// bitangent B = cross(N, T) * w pointing UP the image, i.e. along -V in glTF's top-left UV origin
// (glTF 2.0 §3.7.2.1 "TANGENT"; normal maps are +Y up). This is MikkTSpace's sign negated, because
// MikkTSpace is fed glTF UVs here (the same as feeding it bottom-left UVs, as Blender does).
//
// The algorithm, in the reference's order:
//  1. corners with bit-identical position, normal and UV are welded into one vertex (indices are only
//     a storage detail: two indices with equal attributes are the same vertex, as in the reference);
//  2. triangles with two equal positions are degenerate: they take no part and their corners copy the
//     frame of the first good corner of the same welded vertex (else T = (1,0,0), w = +1);
//  3. per triangle: the UV gradients (eq. 18/19), normalised, signed by the UV winding
//     ("orientation preserving"), and their magnitudes; a triangle with zero UV area or a zero gradient
//     "groups with anything" and contributes nothing;
//  4. around each vertex, the triangles reached over shared edges whose UV winding agrees form a group
//     (so mirrored UVs split into two frames of opposite handedness);
//  5. each group's tangent is the angle-weighted sum of its triangles' gradients projected onto the
//     vertex normal's plane (the reference's 180° angular threshold: subgroups only split on exactly
//     opposite gradients).
// Preconditions: normals.size() == uvs.size() == positions.size(), every index < positions.size(),
// indices.size() a multiple of 3 (a trailing partial triangle is ignored); normals unit length.
// Non-finite inputs give non-finite outputs for the vertices they touch, nothing worse.
#include "vitrine/asset.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace vitrine {

// One frame per triangle corner (result[i] belongs to indices[i]): exactly what the reference produces
// for the same triangles given unindexed. A vertex shared by corners of different groups (a mirror seam
// whose UVs are shared, a UV fold) gets different frames at its corners.
std::vector<glm::vec4> computeTangentsPerCorner(const std::vector<glm::vec3>& positions,
                                                const std::vector<glm::vec3>& normals,
                                                const std::vector<glm::vec2>& uvs,
                                                const std::vector<std::uint32_t>& indices);

// One frame per vertex: the frame of the vertex's first corner in a non-degenerate triangle (else its
// first corner). Equal to the per-corner result wherever a vertex's corners agree, which is every vertex
// of a mesh whose seams (UV and mirror) are split, as glTF files are. Unreferenced vertices get an
// arbitrary unit tangent perpendicular to the normal, w = +1.
std::vector<glm::vec4> computeTangents(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                                       const std::vector<glm::vec2>& uvs, const std::vector<std::uint32_t>& indices);

// Fills p.tangents from p.normals and the UV set `texCoord` (0 or 1) and splits every vertex whose corners
// got different frames into one copy per frame (every attribute duplicated, indices rewritten), so the
// primitive carries exactly the reference's per-corner result. No-op (returns false) when the primitive
// has no normals or lacks that UV set; true when tangents were written.
bool generateTangentsSplitting(asset::Primitive& p, int texCoord = 0);

} // namespace vitrine
