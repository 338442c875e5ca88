#pragma once
// Readers for scan formats that carry one triangle mesh: STL (binary and ASCII), PLY (ASCII, binary
// little and big endian) and Wavefront OBJ (+MTL), and readScene(), which dispatches by extension
// (.stl .ply .obj .gltf .glb; glTF goes to vitrine::readGltf).
//
// Units: STL, PLY and OBJ carry none. Coordinates are multiplied by MeshReadOptions::unitToMm so that
// the asset model holds millimetres (asset.h); the CLI's --units mm|cm|m sets it (1, 10, 1000).
//
// Every reader validates on the way in and returns an error naming the file and the problem, never a
// partial mesh: empty or truncated files, NaN/Inf coordinates, indices out of range, element counts
// that the file size cannot hold, malformed lines. No count a file claims sizes an allocation before it
// is checked against the bytes that follow (PLY: a character and a separator per ascii value, the
// type's bytes per binary one, for elements and lists; STL: 50 bytes a triangle); OBJ has no counts,
// its arrays grow with the lines read. Polygons are triangulated as fans. When a file
// has no normals, smooth area-weighted normals are computed (asset::computeVertexNormals).
#include "vitrine/asset.h"
#include "vitrine/result.h"

#include <filesystem>

namespace vitrine {

struct MeshReadOptions {
    double unitToMm = 1.0;                      // file unit -> mm (1 mm, 10 cm, 1000 m)
    size_t maxFileBytes = size_t(4) << 30;      // refuse larger files
    size_t maxTriangles = size_t(1) << 28;      // refuse meshes with more triangles (after triangulation)
    bool loadImages = true;                     // OBJ map_Kd / glTF images
};

// Binary or ASCII STL. Binary is detected by its size (84 + 50 * count bytes), so a binary file whose
// header happens to start with "solid" is read correctly. Exactly coincident corners are welded
// (STL stores each triangle's corners separately), so the result is an indexed mesh.
Result<asset::Scene> readStl(const std::filesystem::path& path, const MeshReadOptions& options = {});

// PLY 1.0: format ascii / binary_little_endian / binary_big_endian. Vertex properties x y z, optional
// nx ny nz, red green blue [alpha] (uchar 0-255 sRGB-encoded, or float 0-1 linear... see ply_reader.cpp),
// s t / u v / texture_u texture_v. Faces as lists (vertex_indices or vertex_index). Other elements
// and properties are skipped.
Result<asset::Scene> readPly(const std::filesystem::path& path, const MeshReadOptions& options = {});

// Wavefront OBJ: v (with optional r g b vertex colours), vt, vn, f (polygons, negative = relative
// indices, v/vt/vn forms), usemtl, mtllib. MTL: Kd, d, Ns/Pr, Pm, map_Kd (textures become materials
// with a base-colour texture). Corners with different vt/vn are split into separate vertices.
// The files mtllib and map_Kd name must resolve inside the OBJ's folder (symbolic links and ".."
// resolved; the glTF reader's rule for URIs), else the read fails naming the line; names may hold
// spaces (map_Kd: the rest of the line after the MTL options). Each MTL and texture is read once.
// Image files go through the shared pixel limit (image.h, --max-megapixels).
Result<asset::Scene> readObj(const std::filesystem::path& path, const MeshReadOptions& options = {});

// Dispatch by extension (case-insensitive). Unknown extensions are an error.
Result<asset::Scene> readScene(const std::filesystem::path& path, const MeshReadOptions& options = {});

// Millimetres per unit for "mm", "cm", "m", "in"; an error for anything else.
Result<double> unitToMm(const std::string& unit);

} // namespace vitrine
