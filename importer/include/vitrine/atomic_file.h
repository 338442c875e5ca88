#pragma once
// Atomic outputs (docs/architecture.md): every file is written under a temporary name in the same folder and
// renamed over the final name only when complete, so a killed run never leaves a half-written file.
#include "vitrine/result.h"

#include <filesystem>
#include <functional>
#include <span>
#include <string_view>

namespace vitrine {

// Calls write(tmpPath) and renames tmpPath to `path` if it succeeded; removes tmpPath otherwise.
// The temporary name keeps the final extension ("x.png" -> ".x.png.tmp-PID.png").
Result<void> writeAtomically(const std::filesystem::path& path,
                             const std::function<Result<void>(const std::filesystem::path& tmp)>& write);

Result<void> writeFileAtomically(const std::filesystem::path& path, std::span<const char> bytes);
inline Result<void> writeFileAtomically(const std::filesystem::path& path, std::string_view text) {
    return writeFileAtomically(path, std::span<const char>(text.data(), text.size()));
}

// Reads a whole file; refuses files larger than maxBytes (a guard against absurd inputs).
Result<std::vector<char>> readFile(const std::filesystem::path& path, size_t maxBytes = size_t(4) << 30);

} // namespace vitrine
