#pragma once
// The bake stage of the flow (docs/architecture.md): a derived LoD becomes a museum-ready textured model.
//   UV atlas + hardening (pipeline/uv) -> map baking from the master (pipeline/bake) -> export:
//   DIR/derived/<name>.glb   the LoD with uv0, hardened normals, MikkTSpace tangents and a material that
//                            references the maps (embedded level-0 PNGs; every image's full KTX2 mip chain
//                            named in images[i].extras.vitrine_ktx2, docs/gltf-extensions.md)
//   DIR/textures/<name>_{diffuse,normal,height,orm}.{png,ktx2}  (pipeline/bake writeMaps; KTX2 Zstandard)
//                            orm: glTF's packed occlusion (R) / roughness (G = 1 - gloss) / metal (B = 0), built
//                            from the gloss and occlusion chains level by level (bake/orm.h), so the renderer
//                            samples the Toksvig-filtered gloss of each level; the only copy of either map.
// The material: metallic-roughness, metallic 0, KHR_materials_specular at the material class's value, the
// height map as VITRINE_materials_height (scale and offset in mm in the asset model, metres in the file).
// Every file appears atomically; the glb last.
#include "vitrine/pipeline/bake/bake.h"
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/pipeline/progress.h"
#include "vitrine/pipeline/uv/atlas.h"

#include <filesystem>
#include <string>

namespace vitrine::pipeline::package {

struct TexturedLodSettings {
    int size = 0;                    // texture side; 0: the atlas's choice (the A_n <= 2^(2n)/100 F_r rule)
    size_t masterTriangles = 0;      // A_n for the size rule; 0: the master's own count
    uv::AtlasSettings atlas;
    bake::BakeSettings bake;         // bake.size is set from the atlas
};

struct TexturedLodResult {
    std::string name;
    size_t triangles = 0, vertices = 0; // after the atlas's seam splits
    uv::AtlasReport atlas;
    bake::BakeReport bake;
    double heightScaleMm = 0, heightOffsetMm = 0;
    std::vector<std::string> files;     // relative to DIR
    double seconds = 0;
};

// Preconditions: master and lod are valid meshes in mm (what the master and derive stages produce).
Result<TexturedLodResult> bakeTexturedLod(const master::TriMesh& master, const master::TriMesh& lod, const std::string& name,
                                          const std::filesystem::path& dir, const TexturedLodSettings& settings,
                                          const ProgressFn& progress = {});

// The "bake" section of report.json for these LoDs (JSON text), and its merge into DIR/report.json
// (created when absent; other sections kept).
std::string bakeReportJson(const std::vector<TexturedLodResult>& lods, const TexturedLodSettings& settings);
Result<void> mergeReportSection(const std::filesystem::path& dir, const std::string& section, const std::string& json);
// Merges these LoDs into DIR/report.json's "bake" section: an earlier entry of the same name is replaced,
// other LoDs' entries are kept (so `vitrine bake` run per LoD builds up one section).
Result<void> mergeBakeSection(const std::filesystem::path& dir, const std::vector<TexturedLodResult>& lods,
                              const TexturedLodSettings& settings);

} // namespace vitrine::pipeline::package
