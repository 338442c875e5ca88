#pragma once
// ColorChecker Classic reference colours (24 patches, CIELAB under D50), read from the CSV in
// data/colour/colorchecker_refs.csv (compiled into the program) or another file of that form. Patch order is
// X-Rite's: row-major from dark skin (index 0) to black (index 23); patches 19-22 (B4-E4, column and
// row) are neutral 8, 6.5, 5 and 3.5.
#include "vitrine/colour.h"
#include "vitrine/result.h"

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

namespace vitrine::pipeline::colour {

inline constexpr int kPatchCount = 24;
inline constexpr int kChartColumns = 6;
inline constexpr int kChartRows = 4;
inline constexpr int kWhitePatch = 18;
inline constexpr int kBlackPatch = 23;

enum class ReferenceSet {
    XRite2014,  // X-Rite after November 2014 (the default)
    XRite2005,  // X-Rite before November 2014 (GretagMacbeth 2005; OpenCV ccm's "Macbeth")
    BabelColor, // BabelColor average, as published
};

struct ChartReference {
    ReferenceSet set = ReferenceSet::XRite2014;
    std::string name;   // "xrite2014", "xrite2005" or "babelcolor": the name every report carries
    std::string source; // the CSV's source column, e.g. "X-Rite_after_Nov2014_D50"
    std::array<std::string, kPatchCount> patchNames;
    std::array<vitrine::colour::Vec3, kPatchCount> labD50;
};

// "xrite2014" | "xrite2005" | "babelcolor" -> the set; anything else is an error listing the names.
Result<ReferenceSet> parseReferenceSet(const std::string& name);
std::string referenceSetName(ReferenceSet set);

// The repository's data/colour/colorchecker_refs.csv, compiled into the program (pipeline/colour/deps.cmake)
// so that an installed or copied `vitrine` finds it wherever it runs, with no file or variable to set.
std::string_view builtInReferenceCsv();
inline constexpr const char* kBuiltInReferenceName = "colorchecker_refs.csv (built in)"; // its name in messages

// Reads one set from the CSV (header name,L,a,b,source); an empty path reads the built-in copy. Errors
// name the file and the problem: missing file, a malformed or non-finite number, a set with other than
// 24 patches.
Result<ChartReference> loadReference(ReferenceSet set, const std::filesystem::path& csv = {});

} // namespace vitrine::pipeline::colour
