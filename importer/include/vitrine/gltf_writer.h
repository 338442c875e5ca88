#pragma once
// Binary glTF 2.0 (.glb) writer for the asset model. glTF is in metres (glTF 2.0 §3.4 "Coordinate
// System and Units"): positions and node translations are converted from the asset model's
// millimetres here, exactly once. Writes POSITION (with min/max), NORMAL, TANGENT, TEXCOORD_0/1,
// COLOR_0 (float RGBA, linear), uint32 indices, the node hierarchy, metal-rough materials with their
// textures (images embedded as PNG in the binary chunk, 16-bit images as 16-bit PNG), samplers, and the
// extensions of docs/gltf-extensions.md, each only when the material differs from its default:
// KHR_materials_unlit, _specular, _ior, _pbrSpecularGlossiness (beside a metal-rough fallback),
// _diffuse_transmission, _volume (thickness and attenuation distance converted to metres),
// KHR_texture_transform, VITRINE_materials_height (scale and offset in metres), and per image
// extras.vitrine_ktx2 (GltfWriteOptions::imageKtx2Uris).
// Validation: the output passes the Khronos glTF-Validator with no errors (tests/master).
// The file appears atomically. Bad input (an index out of range, a texture without an image,
// NaN positions) is an error naming the file; nothing is written.
#include "vitrine/asset.h"
#include "vitrine/result.h"

#include <filesystem>
#include <string>
#include <vector>

namespace vitrine {

struct GltfWriteOptions {
    std::string generator = "vitrine";
    std::string copyright;
    // Per image (same order as Scene::images; shorter or "" = none): the URI of its KTX2 mip chain, relative
    // to the glb's folder, written as images[i].extras.vitrine_ktx2 (docs/gltf-extensions.md). The level-0
    // PNG is embedded either way, so every glTF viewer still shows the maps.
    std::vector<std::string> imageKtx2Uris;
};

Result<void> writeGlb(const std::filesystem::path& path, const asset::Scene& scene, const GltfWriteOptions& options = {});

} // namespace vitrine
