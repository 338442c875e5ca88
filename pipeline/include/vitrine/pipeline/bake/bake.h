#pragma once
// The map baker (docs/architecture.md, "The flow": UV atlas -> hardening -> rays -> maps -> mips): transfers the detail of
// the master model onto a parameterised derived model as five texture maps with their mip chains.
//
// Units: lengths in MILLIMETRES (master and derived positions, heights, distances in the report).
// Conventions (docs/architecture.md, "Units and conventions"):
//   - uv0 in glTF convention, (0,0) = top-left of the image; texel (x, y) covers uv [x/W, (x+1)/W] x [y/H,
//   (y+1)/H];
//   - normal map: tangent space of vitrine::computeTangents (the frame the renderer's shader builds), +Y up
//     per glTF, linear, encoded n * 0.5 + 0.5;
//   - height: signed displacement along the derived normal, height_mm = heightOffsetMm + heightScaleMm *
//   value,
//     value linear in [0,1] (16-bit);
//   - diffuse: sRGB-encoded (exact IEC 61966-2-1 curve), the only sRGB map; gloss and occlusion linear 8-bit;
//   - gloss g, perceptual roughness r = 1 - g, GGX alpha = r^2 (vitrine/material_math.h).
// Algorithm and formulas: docs/bake.md.
#include "vitrine/asset.h"
#include "vitrine/image.h"
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/pipeline/progress.h"
#include "vitrine/result.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vitrine::pipeline::bake {

// What the surface is made of, where the scan does not say: the diffuse colour of a master without vertex
// colours and the base glossiness g0 of a surface whose normals do not vary inside a texel.
struct MaterialClass {
    std::string name = "plaster";
    glm::vec3 baseColor{0.6f}; // linear
    float glossiness = 0.4f;   // g0 in [0,1]; the renderer's default plaster has roughness 0.6
};

// Where the diffuse map's colour comes from when not from the master's vertex colours: the photographs
// projected onto the master (pipeline/texture/projective.h) or a textured scan's own texture. The baker asks
// it once per supersample, from many threads at once.
class SurfaceColour {
  public:
    virtual ~SurfaceColour() = default;
    // Linear RGB at the point p (mm) of the master's face `face`, (u, v) the barycentrics of its second and
    // third vertex; nullopt where this source has no colour (no photo sees the point): the baker then uses
    // the master's vertex colour, or the material's base colour.
    virtual std::optional<glm::vec3> at(std::uint32_t face, float u, float v, const glm::dvec3& p) const = 0;
};

struct BakeSettings {
    int size = 1024;              // level-0 width = height, texels; 1..16384
    int supersample = 2;          // samples per texel side (baked at size * supersample, box-filtered); 1..4
    double maxDistanceRel = 0.02; // Δmax: search distance along ±normal, fraction of the master's diagonal
    double ambiguityRel = 0.05;   // ambiguity tolerance, fraction of Δmax (BakeReport::ambiguous)
    int dilatePx = 8; // rings of neighbour fill around each island (level-0 texels), then push-pull
    MaterialClass material;
    int normalBits = 8;     // 8 or 16
    int occlusionRays = 32; // hemisphere rays per level-0 texel, shared by its supersamples; 0: none
    double occlusionDistanceRel = 0.05; // occlusion rays' length, fraction of the master's diagonal
    double creaseAngleDeg = 45.0; // the master's normals split where faces meet at more than this (its remesher's feature angle)
    std::shared_ptr<const SurfaceColour> colour; // null: the master's vertex colours (or material.baseColor)
};

struct BakeReport {
    int size = 0, supersample = 0;
    std::size_t samples = 0;    // supersamples inside a derived UV triangle (rays cast along ±normal)
    std::size_t misses = 0;     // of those, no master hit within Δmax either way (filled like padding)
    std::size_t ambiguous = 0;  // near-equal front and back hits, or a thin shell (a second, opposite-facing
                                // surface within ambiguityRel * Δmax beyond the hit); the nearer hit is used
    std::size_t backFacing = 0; // the chosen hit's master normal faces away from the derived normal
    std::size_t uvOverlaps =
        0;                     // supersample centres strictly inside two UV triangles (the first one is used)
    double maxDistanceMm = 0;  // Δmax in mm
    double maxAbsHeightMm = 0; // largest |signed distance| found, mm
    double coveredFraction = 0; // level-0 texels with at least one supersample hitting the master
    double seconds = 0;         // wall time of bakeMaps
};

// Level-0 texel states, for checking the padding: what put a value into each texel.
enum class TexelState : std::uint8_t { Empty = 0, Covered = 1, Dilated = 2, PushPull = 3 };

struct BakedMaps {
    // Mip chains, level 0 first, down to 1x1 (level i is max(1, size >> i) square).
    std::vector<ImageData> diffuse;   // RGBA8, sRGB-encoded (alpha = 1)
    std::vector<ImageData> normal;    // RGBA8 or RGBA16 (normalBits), linear, alpha = 1
    std::vector<ImageData> height;    // R16, linear
    std::vector<ImageData> gloss;     // R8, linear
    std::vector<ImageData> occlusion; // R8, linear
    double heightScaleMm = 0, heightOffsetMm = 0;
    std::vector<TexelState> states; // level 0, row-major, size*size
    BakeReport report;
};

// Bakes the master's detail onto the derived model. Preconditions (each violation is an error, nothing is
// computed): master has triangles with valid indices and finite positions; derived has triangles, uv0 and
// (optionally) normals for every vertex, all finite, valid indices; settings in the ranges above.
// Empty derived normals are replaced by area-weighted smooth normals. The normal map's tangent frames are the
// derived model's own tangents when it has one per vertex (what the renderer then uses), else MikkTSpace per
// corner (vitrine::computeTangentsPerCorner, what the renderer computes for a primitive without tangents).
Result<BakedMaps> bakeMaps(const master::TriMesh& master, const asset::Primitive& derived,
                           const BakeSettings& settings, const ProgressFn& progress = {});

// Writes dir/textures/<stem>_{diffuse,normal,height,orm}.png (level 0) and .ktx2 (the whole mip chain,
// Zstandard-supercompressed; diffuse R8G8B8A8_SRGB, the others linear UNORM). Gloss and occlusion are stored
// only in the ORM map (orm.h: R occlusion, G 1 - gloss), each texel once. Each file appears atomically; on a
// failure the files already written by this call are removed and the error names the file.
Result<void> writeMaps(const std::filesystem::path& dir, const std::string& stem, const BakedMaps& maps);

} // namespace vitrine::pipeline::bake
