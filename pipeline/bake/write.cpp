// writeMaps: the baked maps into the package's textures folder (DESIGN.md, "Package layout").
// Level 0 as PNG (vitrine::writeImage, atomic). TODO(ktx2): the .ktx2 mip chains through vitrine::writeKtx2
// (importer/include/vitrine/ktx2.h) once it is implemented; the chains are already in BakedMaps.
#include "vitrine/pipeline/bake/bake.h"

#include <system_error>

namespace vitrine::pipeline::bake {

Result<void> writeMaps(const std::filesystem::path& dir, const std::string& stem, const BakedMaps& maps) {
    if (stem.empty() || stem.find_first_of("/\\") != std::string::npos)
        return makeError("bake: texture stem '" + stem + "' must be a plain file-name prefix");
    const std::pair<const char*, const std::vector<ImageData>*> entries[] = {
        {"diffuse", &maps.diffuse}, {"normal", &maps.normal}, {"height", &maps.height}, {"gloss", &maps.gloss}, {"occlusion", &maps.occlusion}};
    for (const auto& [name, chain] : entries)
        if (chain->empty() || chain->front().empty()) return makeError("bake: the " + std::string(name) + " map is empty; nothing written");
    const std::filesystem::path textures = dir / "textures";
    std::error_code ec;
    std::filesystem::create_directories(textures, ec);
    if (ec) return makeError(textures.string() + ": cannot create the folder: " + ec.message());
    std::vector<std::filesystem::path> written;
    for (const auto& [name, chain] : entries) {
        const std::filesystem::path png = textures / (stem + "_" + name + ".png");
        if (auto r = writeImage(png, chain->front()); !r) {
            for (const auto& p : written) std::filesystem::remove(p, ec);
            return r.error();
        }
        written.push_back(png);
    }
    return {};
}

} // namespace vitrine::pipeline::bake
