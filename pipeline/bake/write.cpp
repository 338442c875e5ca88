// writeMaps: the baked maps into the package's textures folder (docs/architecture.md, "Package layout").
// Level 0 as PNG (vitrine::writeImage) and every level as KTX2 (vitrine::writeKtx2); each file atomic.
// Diffuse is the only sRGB map (docs/architecture.md, "Units and conventions").
#include "vitrine/ktx2.h"
#include "vitrine/pipeline/bake/bake.h"

#include <system_error>

namespace vitrine::pipeline::bake {

Result<void> writeMaps(const std::filesystem::path& dir, const std::string& stem, const BakedMaps& maps) {
    if (stem.empty() || stem.find_first_of("/\\") != std::string::npos)
        return makeError("bake: texture stem '" + stem + "' must be a plain file-name prefix");
    struct Entry {
        const char* name;
        const std::vector<ImageData>* chain;
        Ktx2Encoding encoding;
    };
    const Entry entries[] = {{"diffuse", &maps.diffuse, Ktx2Encoding::Srgb},
                             {"normal", &maps.normal, Ktx2Encoding::Linear},
                             {"height", &maps.height, Ktx2Encoding::Linear},
                             {"gloss", &maps.gloss, Ktx2Encoding::Linear},
                             {"occlusion", &maps.occlusion, Ktx2Encoding::Linear}};
    for (const auto& [name, chain, encoding] : entries)
        if (chain->empty() || chain->front().empty())
            return makeError("bake: the " + std::string(name) + " map is empty; nothing written");
    const std::filesystem::path textures = dir / "textures";
    std::error_code ec;
    std::filesystem::create_directories(textures, ec);
    if (ec) return makeError(textures.string() + ": cannot create the folder: " + ec.message());
    std::vector<std::filesystem::path> written;
    auto undo = [&] {
        for (const auto& p : written)
            std::filesystem::remove(p, ec);
    };
    for (const auto& [name, chain, encoding] : entries) {
        const std::filesystem::path png = textures / (stem + "_" + name + ".png");
        if (auto r = writeImage(png, chain->front()); !r) return undo(), r.error();
        written.push_back(png);
        const std::filesystem::path ktx = textures / (stem + "_" + name + ".ktx2");
        if (auto r = writeKtx2(ktx, *chain, encoding); !r) return undo(), r.error();
        written.push_back(ktx);
    }
    return {};
}

} // namespace vitrine::pipeline::bake
