// writeMaps: the baked maps into the package's textures folder (docs/architecture.md, "Package layout").
// Level 0 as PNG (vitrine::writeImage) and every level as KTX2 (vitrine::writeKtx2, Zstandard-supercompressed:
// ktx2.h); each file atomic. Diffuse is the only sRGB map (docs/architecture.md, "Units and conventions").
// Gloss and occlusion are stored once, packed into the ORM map (orm.h), which the glTF material names for
// both occlusionTexture and metallicRoughnessTexture (glTF 2.0 §3.9.2, §3.9.3): a separate gloss or
// occlusion file would hold the same texels a second time and nothing would reference it.
#include "vitrine/ktx2.h"
#include "vitrine/pipeline/bake/bake.h"
#include "vitrine/pipeline/bake/orm.h"

#include <system_error>

namespace vitrine::pipeline::bake {

Result<void> writeMaps(const std::filesystem::path& dir, const std::string& stem, const BakedMaps& maps) {
    if (stem.empty() || stem.find_first_of("/\\") != std::string::npos)
        return makeError("bake: texture stem '" + stem + "' must be a plain file-name prefix");
    for (const auto& [name, chain] : {std::pair{"diffuse", &maps.diffuse}, std::pair{"normal", &maps.normal},
                                      std::pair{"height", &maps.height}, std::pair{"gloss", &maps.gloss},
                                      std::pair{"occlusion", &maps.occlusion}})
        if (chain->empty() || chain->front().empty())
            return makeError("bake: the " + std::string(name) + " map is empty; nothing written");
    if (maps.gloss.size() != maps.occlusion.size())
        return makeError("bake: the gloss and occlusion chains have " + std::to_string(maps.gloss.size()) + " and " +
                         std::to_string(maps.occlusion.size()) + " levels; they must match to be packed; nothing written");
    const std::vector<ImageData> orm = ormChain(maps.gloss, maps.occlusion);
    struct Entry {
        const char* name;
        const std::vector<ImageData>* chain;
        Ktx2Encoding encoding;
    };
    const Entry entries[] = {{"diffuse", &maps.diffuse, Ktx2Encoding::Srgb},
                             {"normal", &maps.normal, Ktx2Encoding::Linear},
                             {"height", &maps.height, Ktx2Encoding::Linear},
                             {"orm", &orm, Ktx2Encoding::Linear}};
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
