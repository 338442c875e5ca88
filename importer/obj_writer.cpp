// Wavefront OBJ writer for polygon meshes (obj_writer.h).
#include "vitrine/obj_writer.h"

#include "vitrine/atomic_file.h"
#include "vitrine/colour.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace vitrine {

Result<void> writeObj(const std::filesystem::path& path, std::span<const glm::dvec3> positions, std::span<const glm::vec4> colors,
                      std::span<const std::uint32_t> faceSizes, std::span<const std::uint32_t> indices, const ObjWriteOptions& o) {
    const std::string name = path.string();
    if (!colors.empty() && colors.size() != positions.size()) return makeError(name + ": " + std::to_string(colors.size()) + " colours for " +
                                                                              std::to_string(positions.size()) + " vertices");
    for (const auto& p : positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return makeError(name + ": non-finite vertex coordinate");
    size_t total = 0;
    for (size_t f = 0; f < faceSizes.size(); ++f) {
        if (faceSizes[f] < 3) return makeError(name + ": face " + std::to_string(f) + " has fewer than 3 vertices");
        total += faceSizes[f];
    }
    if (total != indices.size()) return makeError(name + ": face sizes add up to " + std::to_string(total) + ", not " + std::to_string(indices.size()));
    for (auto v : indices)
        if (v >= positions.size()) return makeError(name + ": vertex index " + std::to_string(v) + " out of range");

    std::string text;
    text.reserve(positions.size() * 40 + indices.size() * 8);
    text += "# Wavefront OBJ written by vitrine\n";
    if (!o.comment.empty()) text += "# " + o.comment + "\n";
    char buf[160];
    for (size_t i = 0; i < positions.size(); ++i) {
        const glm::dvec3 p = positions[i] * o.mmToUnit;
        int len;
        if (colors.empty()) {
            len = std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", p.x, p.y, p.z);
        } else {
            auto enc = [&](float c) { return colour::srgbEncode(std::clamp(double(c), 0.0, 1.0)); };
            len = std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g %.6f %.6f %.6f\n", p.x, p.y, p.z, enc(colors[i].r), enc(colors[i].g),
                                enc(colors[i].b));
        }
        text.append(buf, size_t(len));
    }
    size_t at = 0;
    for (auto n : faceSizes) {
        text += 'f';
        for (std::uint32_t k = 0; k < n; ++k) text += ' ' + std::to_string(indices[at++] + 1);
        text += '\n';
    }
    return writeFileAtomically(path, std::string_view(text));
}

} // namespace vitrine
