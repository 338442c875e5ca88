#pragma once
// The diffuse colour of a textured scan (an OBJ + MTL with map_Kd, a glTF with a baseColorTexture, as
// Metashape and RealityCapture export them), as the baker's SurfaceColour (bake.h): a point of the master is
// coloured from the scan's own texture, not from the master's vertex colours, so that texture detail finer
// than the master's vertex spacing reaches the derived models' diffuse maps (issue 15, part 3; docs/bake.md,
// "Diffuse from a textured scan").
//
// The scan is kept as read, its vertices moved into the master's frame by the master stage's similarity
// (ScaleReport::total). The master stage's repair does not move the surface (docs/report.md: it welds
// coincident vertices, drops degenerate and duplicate faces, splits non-manifold edges, re-orients faces,
// removes floaters, fills holes) but it renumbers, splits and drops faces; so the scan's own faces, with
// their UVs, are used here, not the repaired ones: no face map is needed, and the closest point of the
// scan to a master point is the same surface point either way (a filled hole's master points take the
// colour of the hole's rim).
//
// A master point p is coloured by the closest point of the scan (master/aabb_tree.h) within
// searchDistanceMm() (farther: no colour, the baker falls back to the vertex colour), the face's
// barycentric UV there, and its material: base colour factor x COLOR_0 x the base colour texture sampled
// bilinearly in linear light (master/base_colour.h: exact sRGB decoding, sampler wrap modes, uv (0,0) at
// the top left). Several materials and textures per scan are handled face by face.
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/bake/bake.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/base_colour.h"
#include "vitrine/pipeline/master/scale_align.h"

#include <filesystem>
#include <memory>
#include <string>

namespace vitrine::pipeline::bake {

class ScanTexture final : public SurfaceColour {
  public:
    // The scene's primitives (every mesh instance, in world coordinates, as master::meshFromScene merges
    // them), moved by toMaster. nullptr when no primitive has a base colour texture it can sample (no
    // texture, or no UVs of the texture's set): the scan's colours are then its vertex colours.
    static std::shared_ptr<const ScanTexture> fromScene(asset::Scene scene, const master::Similarity& toMaster);
    // readScene(scan, read), then fromScene. The reader's errors are returned as they are: each names the
    // file (a map_Kd or glTF image that cannot be read is an error of the reader, naming the image).
    static Result<std::shared_ptr<const ScanTexture>> read(const std::filesystem::path& scan, const MeshReadOptions& read,
                                                           const master::Similarity& toMaster);

    ScanTexture(const ScanTexture&) = delete;
    ScanTexture& operator=(const ScanTexture&) = delete;

    // SurfaceColour: the colour at the master point p (face and barycentrics unused: the scan is searched
    // from p itself). Thread-safe.
    std::optional<glm::vec3> at(std::uint32_t face, float u, float v, const glm::dvec3& p) const override;
    // Linear RGB at the scan's closest point to p (mm, master frame), nullopt beyond searchDistanceMm().
    std::optional<glm::vec3> colourNear(const glm::dvec3& p) const;

    // The master's vertex colours from the texture: each vertex gets the mean colour over its barycentric
    // dual cell (a third of every face around it, four samples per face corner, area-weighted), not a point
    // sample, which would alias a texture finer than the vertex spacing. A vertex none of whose samples
    // finds the scan keeps its colour (or gets kScanAlbedo when the mesh had none).
    void colourVertices(master::TriMesh& mesh) const;
    // The fraction of mesh's vertices (every one, or an even stride of 20,000 of them) within
    // searchDistanceMm() of the scan: about 1 for the master made from this scan.
    double coverage(const master::TriMesh& mesh) const;

    double searchDistanceMm() const { return m_searchMm; }
    const std::string& sourcePath() const { return m_scene.sourcePath; }
    // One line for the operator and report.json: the file, its textured faces and each image's size.
    std::string describe() const;

  private:
    ScanTexture(asset::Scene scene, const master::Similarity& toMaster);
    glm::vec3 colourAt(const master::ClosestPoint& c) const;

    asset::Scene m_scene;                                  // owns the images the maps point into
    std::vector<std::optional<master::BaseColourMap>> m_maps; // per material
    std::vector<glm::vec4> m_factors;                      // per material
    master::TriMesh m_mesh;                                // the scan's faces in the master's frame (mm)
    std::vector<std::array<glm::vec2, 3>> m_uv;            // per face corner, the texture's UV set
    std::vector<std::array<glm::vec4, 3>> m_tint;          // per face corner COLOR_0; empty when no primitive has it
    std::vector<std::int32_t> m_material;                  // per face; -1: none
    std::size_t m_texturedFaces = 0;
    double m_searchMm = 0;
    std::unique_ptr<master::AabbTree> m_tree;              // over m_mesh (built last; m_mesh never changes)
};

} // namespace vitrine::pipeline::bake
