// `--lod` parsing (lod_args.h).
#include "lod_args.h"

#include "args.h"

#include <cctype>

namespace vitrine::app {

Result<std::vector<pipeline::derive::LodSpec>> parseLodList(const std::string& text) {
    std::vector<pipeline::derive::LodSpec> lods;
    for (const std::string& item : split(text, ',')) {
        const auto parts = split(item, ':');
        if (parts.empty() || parts[0].empty() || parts.size() > 2) return makeError("--lod '" + item + "': expected NAME:N");
        for (char c : parts[0])
            if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return makeError("--lod: bad level name '" + parts[0] + "'");
        pipeline::derive::LodSpec lod{parts[0], 0};
        if (parts.size() == 2) {
            auto n = parseInt(parts[1], "--lod " + parts[0]);
            if (!n) return n.error();
            if (*n < 4) return makeError("--lod " + parts[0] + ": the budget must be at least 4 triangles");
            lod.triangles = size_t(*n);
        } else if (lod.name != "mid" && lod.name != "low" && lod.name != pipeline::derive::kQuadLevel) {
            return makeError("--lod " + lod.name + ": needs a triangle count (NAME:N)");
        }
        for (const auto& other : lods)
            if (other.name == lod.name) return makeError("--lod: level '" + lod.name + "' given twice");
        lods.push_back(lod);
    }
    return lods;
}

} // namespace vitrine::app
