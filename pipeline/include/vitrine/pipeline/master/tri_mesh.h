#pragma once
// TriMesh: the master stage's working mesh. Double-precision positions in millimetres, optional
// linear RGBA vertex colours, triangles as vertex triplets. Plain data; the stage functions
// (repair, scale, classify, remesh) take and return it.
#include "vitrine/asset.h"
#include "vitrine/result.h"

#include <array>
#include <cstdint>
#include <vector>

namespace vitrine::pipeline::master {

struct TriMesh {
    std::vector<glm::dvec3> positions;          // mm
    std::vector<glm::vec4> colors;              // linear RGBA; empty or one per vertex
    std::vector<std::array<std::uint32_t, 3>> faces;

    bool hasColors() const { return !colors.empty() && colors.size() == positions.size(); }
};

struct Box {
    glm::dvec3 min{1e300}, max{-1e300};
    void extend(const glm::dvec3& p) { min = glm::min(min, p), max = glm::max(max, p); }
    glm::dvec3 size() const { return max - min; }
    double diagonal() const { return min.x > max.x ? 0.0 : glm::length(max - min); }
};

// Every mesh instance of the scene, in world coordinates (mm), merged into one TriMesh. The master is a
// geometry + vertex colour model: when any primitive carries colour (COLOR_0 or a base colour texture),
// every vertex gets primitiveColours' value (a primitive without either gets its material's base colour),
// so a textured photogrammetry scan keeps its colours at the mesh's resolution (texture detail finer than
// the vertex spacing is lost here). Texture coordinates are dropped: `vitrine master`, `process` and `bake`
// read a textured scan again for its texture (bake/scan_texture.h, package/scan_colour.h), which then
// colours the master's vertices and the derived models' diffuse maps. Error when the scene has no triangles.
Result<TriMesh> meshFromScene(const asset::Scene& scene);

// Linear RGBA per vertex: COLOR_0 x the base colour factor x the base colour texture (diffuse texture and
// factor for specular-glossiness) sampled bilinearly, in linear light, at the vertex's UV (with its
// KHR_texture_transform and sampler wrap). Empty when the primitive has neither COLOR_0 nor a texture it
// can sample (no UVs of that set). Without a material, COLOR_0 is taken as it is (a coloured PLY scan).
std::vector<glm::vec4> primitiveColours(const asset::Scene& scene, const asset::Primitive& p);

// One primitive (float positions, smooth normals, colours) and a scene holding it.
// creaseAngleDeg > 0: normals are split where faces meet at more than that angle (vertices duplicated
// there), so flat faces of a low-poly model stay flat; 0: one smooth normal per vertex.
asset::Primitive toPrimitive(const TriMesh& mesh, double creaseAngleDeg = 0.0);

// The material of an untextured scan model (the master, a derived model before baking): a dielectric
// plaster of base colour kScanAlbedo and perceptual roughness kScanRoughness — the class the baker assumes
// where the scan has no colour (bake::MaterialClass) and the renderer's default for bare geometry — so that
// a model before and after baking is lit alike. With vertex colours, the base colour factor is 1 (COLOR_0
// carries the colour).
inline constexpr float kScanAlbedo = 0.6f;
inline constexpr float kScanRoughness = 0.6f;
asset::Material scanMaterial(const std::string& name, bool hasColours);

Box bounds(const TriMesh& mesh);
double meanEdgeLength(const TriMesh& mesh);   // over unique undirected edges, mm
double surfaceArea(const TriMesh& mesh);      // mm^2
double signedVolume(const TriMesh& mesh);     // mm^3 (divergence theorem; meaningful when closed)

// Merges vertices at bit-identical positions (the copies a glb carries along normal creases and UV seams),
// keeping the first one's colour; returns how many were merged. Faces are renumbered; a face that then
// repeats a vertex is removed: its corners were distinct vertices at one position, so it has no area (a
// master written in double and read back from its glb in float can hold such slivers).
size_t weldExactDuplicates(TriMesh& mesh);

// Removes vertices no face uses, renumbering faces (colours follow).
void compactVertices(TriMesh& mesh);

// 1-to-4 subdivision at edge midpoints: the same (flat-faced) surface, four times denser; colours are
// averaged. Each face (a, b, c) becomes (a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca).
TriMesh subdivideMidpoints(const TriMesh& mesh);

} // namespace vitrine::pipeline::master
