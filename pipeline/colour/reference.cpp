#include "vitrine/pipeline/colour/reference.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace vitrine::pipeline::colour {

Result<ReferenceSet> parseReferenceSet(const std::string& name) {
    if (name == "xrite2014") return ReferenceSet::XRite2014;
    if (name == "xrite2005") return ReferenceSet::XRite2005;
    if (name == "babelcolor") return ReferenceSet::BabelColor;
    return makeError("unknown reference set '" + name + "' (expected xrite2014, xrite2005 or babelcolor)");
}

std::string referenceSetName(ReferenceSet set) {
    switch (set) {
    case ReferenceSet::XRite2014: return "xrite2014";
    case ReferenceSet::XRite2005: return "xrite2005";
    case ReferenceSet::BabelColor: return "babelcolor";
    }
    return "?";
}

std::filesystem::path defaultReferenceCsv() {
    if (const char* dir = std::getenv("VITRINE_SHARED_DATA"); dir && *dir)
        return std::filesystem::path(dir) / "colorchecker_refs.csv";
#ifdef VITRINE_COLOUR_DEFAULT_REFERENCE_CSV
    return VITRINE_COLOUR_DEFAULT_REFERENCE_CSV;
#else
    return "colorchecker_refs.csv";
#endif
}

namespace {

// The CSV's source column for each set (the "converted from xyY" BabelColor variant is not offered:
// it differs from the published one by < 0.05 ΔE00).
const char* sourceOf(ReferenceSet set) {
    switch (set) {
    case ReferenceSet::XRite2014: return "X-Rite_after_Nov2014_D50";
    case ReferenceSet::XRite2005: return "X-Rite_before_Nov2014_D50";
    case ReferenceSet::BabelColor: return "BabelColor_Avg_D50_Lab_published";
    }
    return "";
}

// Splits one CSV line; fields may be double-quoted (and then hold commas).
std::vector<std::string> splitCsvLine(const std::string& line) {
    std::vector<std::string> out(1);
    bool quoted = false;
    for (char c : line) {
        if (c == '"') quoted = !quoted;
        else if (c == ',' && !quoted) out.emplace_back();
        else if (c != '\r') out.back() += c;
    }
    return out;
}

bool parseFinite(const std::string& s, double& v) {
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return end != s.c_str() && *end == '\0' && std::isfinite(v);
}

} // namespace

Result<ChartReference> loadReference(ReferenceSet set, const std::filesystem::path& csv) {
    const std::string file = csv.string();
    std::ifstream in(csv);
    if (!in) return makeError(file + ": cannot open the ColorChecker reference file");
    ChartReference ref;
    ref.set = set;
    ref.name = referenceSetName(set);
    const std::string wanted = sourceOf(set);
    std::string line;
    int lineNo = 0, count = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        if (lineNo == 1 || line.empty()) continue; // header
        const auto f = splitCsvLine(line);
        if (f.size() != 5) return makeError(file + ": line " + std::to_string(lineNo) + ": expected 5 fields");
        // Sources may carry a parenthesised remark ("X-Rite_before_Nov2014_D50(=GretagMacbeth2005;...)").
        if (f[4].rfind(wanted, 0) != 0 || (f[4].size() > wanted.size() && f[4][wanted.size()] != '(')) continue;
        vitrine::colour::Vec3 lab{};
        for (int k = 0; k < 3; ++k)
            if (!parseFinite(f[1 + k], lab[k]))
                return makeError(file + ": line " + std::to_string(lineNo) + ": '" + f[1 + k] + "' is not a finite number");
        if (count >= kPatchCount) return makeError(file + ": set " + wanted + " has more than 24 patches");
        ref.labD50[count] = lab;
        ref.patchNames[count] = f[0];
        ref.source = f[4];
        ++count;
    }
    if (count != kPatchCount)
        return makeError(file + ": set " + wanted + " has " + std::to_string(count) + " patches, expected 24");
    return ref;
}

} // namespace vitrine::pipeline::colour
