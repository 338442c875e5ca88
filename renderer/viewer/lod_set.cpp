// Finding a package's levels of detail (see lod_set.h).
#include "vitrine/renderer/lod_set.h"

#include <system_error>

namespace vitrine::render {

const char* lodName(Lod lod) {
    switch (lod) {
    case Lod::Mid: return "mid";
    case Lod::Low: return "low";
    case Lod::Quad: return "quad";
    default: return "master";
    }
}

std::optional<Lod> parseLod(const std::string& name) {
    if (name == "master") return Lod::Master;
    if (name == "mid") return Lod::Mid;
    if (name == "low") return Lod::Low;
    if (name == "quad") return Lod::Quad;
    return std::nullopt;
}

std::optional<Lod> LodSet::lighter(Lod l) const {
    for (int i = int(l) + 1; i <= int(Lod::Low); ++i)
        if (has(Lod(i))) return Lod(i);
    return std::nullopt;
}

Result<LodSet> findLods(const std::filesystem::path& model) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(model, ec)) return makeError(model.string() + ": no such file or folder");
    LodSet set;
    fs::path folder;
    if (fs::is_directory(model, ec)) {
        folder = model;
        if (!fs::is_regular_file(model / "master.glb", ec))
            return makeError(model.string() + ": a package folder must hold master.glb (docs/architecture.md, package layout)");
        set.files[0] = model / "master.glb";
    } else {
        set.files[0] = model;
        if (model.filename() == "master.glb") folder = model.parent_path();
    }
    if (!folder.empty()) {
        // The master's map is the scan coloured by the master's deviation from it (vitrine process).
        if (const fs::path d = folder / "master_deviation.glb"; fs::is_regular_file(d, ec)) set.deviation[size_t(Lod::Master)] = d;
        for (Lod l : {Lod::Mid, Lod::Low, Lod::Quad}) {
            const fs::path f = folder / "derived" / (std::string(lodName(l)) + ".glb");
            if (fs::is_regular_file(f, ec)) set.files[size_t(l)] = f;
            const fs::path d = folder / "derived" / (std::string(lodName(l)) + "_deviation.glb");
            if (fs::is_regular_file(d, ec)) set.deviation[size_t(l)] = d;
        }
    }
    return set;
}

} // namespace vitrine::render
