#pragma once
// glTF 2.0 reader (.gltf with external or data-URI buffers and images, and .glb) into the asset model.
// Supported: meshes (triangles), node hierarchy, metallic-roughness materials and textures, cameras,
// KHR_lights_punctual, KHR_materials_specular, KHR_materials_ior, KHR_materials_pbrSpecularGlossiness,
// KHR_materials_unlit, KHR_texture_transform, KHR_materials_diffuse_transmission, KHR_materials_volume,
// VITRINE_materials_height (docs/gltf-extensions.md). Images are decoded with OpenImageIO (alpha as stored).
// A primitive whose material has a normal texture but which has no TANGENT gets MikkTSpace tangents
// (vitrine/tangents.h, generateTangentsSplitting: vertices may be split at mirror seams).
// images[i].extras.vitrine_ktx2 names the image's KTX2 mip chain (relative to the file's folder, at most
// one level up); it fills Scene::imageLevels[i]. A missing, malformed, mis-sized or out-of-package KTX2
// is a warning in Scene::warnings, never an error: level 0 comes from the embedded image either way.
//
// Positions, translations, clip planes, light ranges, volume thickness / attenuation distance and height
// scale / offset are converted from metres to millimetres.
// Everything is validated: accessor and buffer-view bounds, index values, attribute types, image and
// buffer references, URIs (none may leave the asset's folder), counts and sizes (GltfReadOptions: what
// the accessors decode in all is bounded by the bytes of the file and its buffers; images go through
// the shared pixel limit of image.h). Any problem is an
// error naming the file and the element ("scene.glb: accessor 3: ..."); there is no partial load.
#include "vitrine/asset.h"
#include "vitrine/result.h"

#include <filesystem>

namespace vitrine {

// Limits that keep what a file can make the reader allocate proportional to the file's bytes (the
// file itself, its external buffers and images), whatever counts its JSON claims:
struct GltfReadOptions {
    size_t maxFileBytes = size_t(2) << 30;     // .glb / .gltf file and each external buffer
    size_t maxExternalBytes = size_t(4) << 30; // all external buffers and images read, together (a URI
                                               // may be referenced many times; each read counts)
    size_t maxVertices = size_t(1) << 28;      // per primitive
    size_t maxTotalTriangles = size_t(1) << 28;
    // Accessors' decoded data in all (floats and indices, bytes). 0: 16 x the bytes of the file and its
    // buffers, plus 64 MiB (a primitive may share another's accessors; 16 sharings of every byte fit).
    size_t maxDecodedBytes = 0;
    // Elements of accessors without a bufferView (zeros, glTF 2.0 §3.6.2.3), in all: 2^20 (48 MiB as
    // VEC3 floats), as they cost no bytes of the file.
    size_t maxZeroFilledElements = size_t(1) << 20;
    bool loadImages = true;                    // false: textures keep their indices, images stay empty
};

Result<asset::Scene> readGltf(const std::filesystem::path& path, const GltfReadOptions& options = {});

} // namespace vitrine
