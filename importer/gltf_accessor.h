#pragma once
// Bounds-checked reading of glTF accessors (glTF 2.0 §3.6.2 "Accessors", §3.6.2.4 "Data alignment",
// §3.6.2.3 "Sparse accessors"). Private to the glTF reader.
#include "vitrine/result.h"

#include <tiny_gltf.h>

#include <cstdint>
#include <string>
#include <vector>

namespace vitrine::gltf {

// What the accessors of one file may decode in all (glTF lets any number of primitives reference the
// same accessor, and an accessor without a bufferView is `count` zeros from no data at all, so neither a
// per-accessor check nor the file size bounds the total). Every read charges its output here first.
struct DecodeBudget {
    size_t maxBytes = 0;            // decoded floats and indices, bytes, in all
    size_t maxZeroFilled = 0;       // elements of accessors without a bufferView, in all
    size_t bytes = 0, zeroFilled = 0;
    std::string rule;               // how maxBytes was set, for messages
};

// Reads accessor `index` as floats, `components` per element (the accessor's type must have exactly that
// many). Integer component types are converted as the spec says: normalized -> [0,1] or [-1,1].
// `allowed` lists accepted component types (TINYGLTF_COMPONENT_TYPE_*).
Result<std::vector<float>> readFloats(const tinygltf::Model& model, int index, int components,
                                      std::initializer_list<int> allowed, size_t maxCount, DecodeBudget& budget,
                                      const std::string& what);

// Reads an index accessor (SCALAR, unsigned byte/short/int); does not check the values.
Result<std::vector<std::uint32_t>> readIndices(const tinygltf::Model& model, int index, size_t maxCount,
                                               DecodeBudget& budget, const std::string& what);

} // namespace vitrine::gltf
