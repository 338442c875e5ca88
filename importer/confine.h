#pragma once
// Confinement of the files a model names (glTF URIs, OBJ mtllib, MTL map_Kd): each must resolve, after
// symbolic links and "..", inside the model's own folder, so that a downloaded model cannot make a
// reader open /etc/passwd or ../../secret (glTF 2.0 §2.8 leaves URI resolution to the client; this is
// the client's rule). Private to the importer.
#include <filesystem>

namespace vitrine::detail {

// True when `p` (existing or not) resolves inside `root`, which must itself be canonical.
inline bool insideFolder(const std::filesystem::path& root, const std::filesystem::path& p) {
    std::error_code ec;
    const std::filesystem::path c = std::filesystem::weakly_canonical(p, ec);
    if (ec) return false;
    auto r = root.begin(), q = c.begin();
    for (; r != root.end(); ++r, ++q)
        if (q == c.end() || *r != *q) return false;
    return true;
}

} // namespace vitrine::detail
