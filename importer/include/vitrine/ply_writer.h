#pragma once
// PLY writer (binary little endian, or ASCII) for one triangle primitive: positions, normals, vertex
// colours (linear in the asset model, written as 8-bit sRGB-encoded red/green/blue/alpha as scanners
// and MeshLab expect), texture coordinates (s t, v up) and triangle faces.
// Positions are written in millimetres (times PlyWriteOptions::mmToUnit), as float or, with
// doublePositions, as double: pass `precisePositions` (same size as primitive.positions) to write a
// double-precision geometry without rounding it through float first.
// The file appears atomically (vitrine::writeAtomically). Errors name the file.
#include "vitrine/asset.h"
#include "vitrine/result.h"

#include <filesystem>
#include <string>
#include <vector>

namespace vitrine {

struct PlyWriteOptions {
    bool binary = true;
    bool doublePositions = false; // "full precision": x y z as double
    double mmToUnit = 1.0;
    std::string comment;          // one header comment line (e.g. "vitrine master, units mm")
};

Result<void> writePly(const std::filesystem::path& path, const asset::Primitive& primitive, const PlyWriteOptions& options = {},
                      const std::vector<glm::dvec3>* precisePositions = nullptr);

} // namespace vitrine
