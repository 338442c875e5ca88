// libFuzzer harness: vitrine::readGltf on one .gltf (JSON, buffers and images as data URIs) or .glb
// (binary container) file. Built twice (CMake: VITRINE_FUZZ_GLTF_EXT), so that each gets its own corpus
// and dictionary; readGltf itself tells the two apart by the "glTF" magic (glTF 2.0 §4.4.3), not the name.
// The file is alone in a per-process folder, so any external URI is missing and must be an error.
#include "fuzz_support.h"

#include "vitrine/gltf_reader.h"

#ifndef VITRINE_FUZZ_GLTF_EXT
#error "VITRINE_FUZZ_GLTF_EXT must be \".gltf\" or \".glb\""
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
    const auto path = vitrine::fuzz::writeScratch(std::string("input") + VITRINE_FUZZ_GLTF_EXT, data, size);
    vitrine::GltfReadOptions options; // the defaults the CLI uses, images decoded
    auto scene = vitrine::readGltf(path, options);
    vitrine::fuzz::checkResult(scene, path.string());
    if (scene) vitrine::fuzz::checkScene(*scene, false);
    return 0;
}
