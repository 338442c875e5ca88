#pragma once
// The models a `vitrine view MODEL` can switch between (docs/architecture.md, "Package layout"):
//   MODEL a package folder      -> OUT/master.glb, OUT/derived/mid.glb, OUT/derived/low.glb and
//                                  OUT/derived/quad.glb (the quad-dominant level, triangulated)
//   MODEL .../master.glb        -> the same, when derived/ lies beside it
//   any other model file        -> that file alone, as "master"
// and, for each level, its deviation-coloured twin (derived/<lod>_deviation.glb; for the master,
// master_deviation.glb: the scan coloured by the master's deviation from it) when present.
// Levels are found on disk here and read lazily (a master can be large).
#include "vitrine/asset.h"
#include "vitrine/result.h"

#include <array>
#include <filesystem>
#include <optional>
#include <string>

namespace vitrine::render {

// Quad is last: it is another kind of surface (quad-dominant remesh, for modellers), not the next lighter
// decimation, so the automatic switch to a lighter level never goes to it.
enum class Lod { Master = 0, Mid = 1, Low = 2, Quad = 3 };
inline constexpr int kLodCount = 4;
const char* lodName(Lod lod);
// "master", "mid", "low", "quad"; nullopt otherwise.
std::optional<Lod> parseLod(const std::string& name);

struct LodSet {
    std::array<std::filesystem::path, kLodCount> files;     // empty where the level is missing
    std::array<std::filesystem::path, kLodCount> deviation; // empty where there is no deviation map
    bool has(Lod l) const { return !files[size_t(l)].empty(); }
    // The next lighter decimated level (mid, low) that exists after `l`, if any; never quad.
    std::optional<Lod> lighter(Lod l) const;
};

// Errors: MODEL does not exist; a folder without master.glb.
Result<LodSet> findLods(const std::filesystem::path& model);

} // namespace vitrine::render
