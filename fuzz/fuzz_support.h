#pragma once
// Shared pieces of the libFuzzer harnesses (docs/testing.md, "Fuzzing"): a per-process scratch folder
// for the readers that take a path, and the oracles every harness applies to a reader's answer.
//
// The oracles are the readers' own contracts (importer/include/vitrine/*.h): a refused input is an
// error whose message names the file; an accepted one is a scene that downstream code may use without
// re-checking (asset.h: "Readers validate on the way in; nothing downstream re-checks indices"). A broken
// contract aborts, which libFuzzer reports as a crash and keeps the input, like an ASan or UBSan report.
#include "vitrine/asset.h"
#include "vitrine/result.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace vitrine::fuzz {

// This process's scratch folder ($TMPDIR or /tmp, "vitrine-fuzz-PID-XXXXXX"), created on first use and
// removed at exit; parallel fuzzing jobs never share files.
const std::filesystem::path& scratchDir();

// Writes `bytes` to scratchDir()/name (replacing it) and returns the path.
std::filesystem::path writeScratch(const std::string& name, std::string_view bytes);
inline std::filesystem::path writeScratch(const std::string& name, const std::uint8_t* data, size_t size) {
    return writeScratch(name, std::string_view(reinterpret_cast<const char*>(data), size));
}

// Aborts with `what` on stderr.
[[noreturn]] void contractBroken(const std::string& what);

// A refused input: the message must be non-empty and name `file` (the README's "a clear message naming
// the file and the problem").
void checkError(const Error& error, const std::string& file);

// An accepted scene: every index in range, every per-vertex array as long as positions or empty, node,
// material, texture, image and sampler references in range, decoded images as large as they claim.
// `finitePositions`: the STL, PLY and OBJ readers promise to refuse NaN/Inf coordinates (mesh_readers.h).
void checkScene(const asset::Scene& scene, bool finitePositions);

template <typename T> void checkResult(const Result<T>& r, const std::string& file) {
    if (!r) checkError(r.error(), file);
}

} // namespace vitrine::fuzz
