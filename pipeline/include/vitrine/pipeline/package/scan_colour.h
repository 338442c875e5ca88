#pragma once
// Where a package's colours come from when the scan is textured (issue 15, part 3; docs/bake.md, "Diffuse
// from a textured scan"): the scan's own base colour texture (bake/scan_texture.h) colours the master's
// vertices and is the source of every level's diffuse map, instead of the vertex colours the master stage
// sampled at the scan's vertices. `vitrine process`, `vitrine master` and `vitrine bake` call these.
#include "vitrine/pipeline/bake/scan_texture.h"
#include "vitrine/pipeline/master/master.h"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace vitrine::pipeline::package {

// When `scan` has a base colour texture (master.scanTextured): reads it again in the master's frame (master.scale.total, the
// units of settings.read), recolours master.master's vertices from it (ScanTexture::colourVertices), sets
// master.colourSource, and, when `bake` is given, makes it bake->colour. An untextured scan changes nothing
// and gives nullptr. Errors (each names the file): the scan cannot be read again, or its texture covers
// under 90 % of the master (then it is not this master's scan).
Result<std::shared_ptr<const bake::ScanTexture>> useScanTexture(const std::filesystem::path& scan, const master::MasterSettings& settings,
                                                                master::MasterResult& master, bake::BakeSettings* bake = nullptr);

// For `vitrine bake MASTER ...`: the textured scan the master was made from, found through the report.json
// beside MASTER (its "source", "unit_to_mm" and "scale.total_transform", written by the master stage), or
// the given `scan` (nonempty) with that report's transform and units (identity and `read` without one).
// nullptr, with *note saying why, when there is no report or it names no scan that exists here, or the scan
// is untextured: the diffuse then comes from the master's vertex colours. Errors: a report that is not the
// master stage's JSON, a scan that cannot be read (a missing texture file among them), a texture that does
// not cover the master (as above).
Result<std::shared_ptr<const bake::ScanTexture>> scanTextureForMaster(const std::filesystem::path& masterFile, const master::TriMesh& masterMesh,
                                                                      const std::filesystem::path& scan, const MeshReadOptions& read,
                                                                      std::string* note);

// The evidence's reference for a textured scan (`vitrine process`, docs/bake.md): the master's vertex colours
// cannot hold texture detail finer than its vertices, so the derived models are compared with the scan
// itself: as read, with its base colour textures, factors and COLOR_0, under one root node applying
// master.scale.total (the master's frame), every material otherwise the master's (scanMaterial: dielectric,
// roughness kScanRoughness; the scan's other maps dropped), so that its render differs from the master's by
// the texture detail only. nullopt for an untextured scan (master.scanTextured false). Errors: the scan
// cannot be read again (naming the file).
Result<std::optional<asset::Scene>> texturedScanReference(const std::filesystem::path& scan, const master::MasterSettings& settings,
                                                          const master::MasterResult& master);

} // namespace vitrine::pipeline::package
