#pragma once
// Wavefront OBJ writer for polygon meshes (quads kept, for modellers): "v x y z [r g b]" lines and
// "f a b c [d ...]" lines with 1-based indices, in the order given (counter-clockwise faces stay so).
// Positions are millimetres in the asset model and are written times ObjWriteOptions::mmToUnit (OBJ
// carries no unit; the header comment names it). Vertex colours (linear RGBA) are written, when given,
// as MeshLab-style 0-1 values of the sRGB encoding, which is what readObj() expects; alpha is dropped.
// Bad input (a face of fewer than 3 vertices, an index out of range, non-finite coordinates, colours
// not one per vertex) is an error naming the file; nothing is written then. The file appears
// atomically (vitrine::writeAtomically).
#include "vitrine/result.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace vitrine {

struct ObjWriteOptions {
    double mmToUnit = 1.0;
    std::string comment; // one header comment line (e.g. "vitrine derive --method quad, units mm")
};

// faceSizes[k] vertices per face, their indices one after another in `indices` (0-based).
Result<void> writeObj(const std::filesystem::path& path, std::span<const glm::dvec3> positions, std::span<const glm::vec4> colors,
                      std::span<const std::uint32_t> faceSizes, std::span<const std::uint32_t> indices, const ObjWriteOptions& options = {});

} // namespace vitrine
