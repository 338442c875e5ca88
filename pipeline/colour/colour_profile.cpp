#include "vitrine/pipeline/colour/colour_profile.h"

#include "vitrine/atomic_file.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace vitrine::pipeline::colour {

Result<void> saveProfile(const std::filesystem::path& path, const Calibration& c) {
    nlohmann::json j;
    j["vitrine_colour_profile"] = 1;
    j["method"] = fitMethodName(c.model.method);
    j["tone_exponent"] = c.model.toneExponent;
    j["gains"] = {c.model.gains[0], c.model.gains[1], c.model.gains[2]};
    j["matrix"] = c.model.matrix;
    j["input_encoding"] = inputEncodingName(c.encoding);
    j["reference"] = c.report.reference;
    j["report"] = nlohmann::json::parse(reportJson(c.report));
    j["input_exposure_stops"] = std::isfinite(c.report.inputExposureStops) ? nlohmann::json(c.report.inputExposureStops)
                                                                            : nlohmann::json(nullptr);
    const std::string text = j.dump(2) + "\n";
    auto ok = writeFileAtomically(path, std::string_view(text));
    if (!ok) return makeError(path.string() + ": cannot write the colour profile: " + ok.message());
    return {};
}

Result<ColourProfile> loadProfile(const std::filesystem::path& path) {
    const std::string name = path.string();
    auto bytes = readFile(path, size_t(16) << 20);
    if (!bytes) return makeError(name + ": cannot read the colour profile: " + bytes.message());
    nlohmann::json j = nlohmann::json::parse(bytes->begin(), bytes->end(), nullptr, false);
    if (j.is_discarded() || !j.is_object()) return makeError(name + ": not a JSON colour profile");
    if (!j.contains("vitrine_colour_profile") || j["vitrine_colour_profile"] != 1)
        return makeError(name + ": not a Vitrine colour profile (version 1)");
    ColourProfile p;
    if (!j.contains("method") || !j["method"].is_string()) return makeError(name + ": 'method' is missing or not a string");
    auto m = parseFitMethod(j["method"].get<std::string>());
    if (!m || !m.value()) return makeError(name + ": " + (m ? std::string("method 'auto' is not a fitted model") : m.message()));
    p.model.method = **m;
    const auto& g = j.value("gains", nlohmann::json());
    if (!g.is_array() || g.size() != 3) return makeError(name + ": 'gains' must hold 3 numbers");
    for (int c = 0; c < 3; ++c) {
        if (!g[c].is_number() || !std::isfinite(g[c].get<double>())) return makeError(name + ": 'gains' holds a non-number");
        p.model.gains[c] = g[c].get<double>();
    }
    const auto& mat = j.value("matrix", nlohmann::json());
    const size_t want = size_t(3) * termCount(p.model.method);
    if (!mat.is_array() || mat.size() != want)
        return makeError(name + ": 'matrix' must hold " + std::to_string(want) + " numbers for method " + j["method"].get<std::string>());
    for (const auto& v : mat) {
        if (!v.is_number() || !std::isfinite(v.get<double>())) return makeError(name + ": 'matrix' holds a non-number");
        p.model.matrix.push_back(v.get<double>());
    }
    const auto& tone = j.value("tone_exponent", nlohmann::json(1.0));
    if (!tone.is_number() || !(tone.get<double>() > 0.1 && tone.get<double>() < 10))
        return makeError(name + ": 'tone_exponent' must be a number in (0.1, 10)");
    p.model.toneExponent = tone.get<double>();
    // j.value(key, std::string) throws nlohmann::type_error for a non-string, which ended as exit 3
    // ("internal error"); every key's type is checked and a wrong one named instead.
    auto text = [&](const char* key, const std::string& fallback) -> Result<std::string> {
        if (!j.contains(key)) return fallback;
        if (!j[key].is_string()) return makeError(name + ": '" + key + "' must be a string, not " + j[key].type_name());
        return j[key].get<std::string>();
    };
    auto encName = text("input_encoding", "auto");
    if (!encName) return encName.error();
    auto enc = parseInputEncoding(*encName);
    if (!enc) return makeError(name + ": 'input_encoding': " + enc.message());
    p.encoding = *enc;
    auto reference = text("reference", "");
    if (!reference) return reference.error();
    p.reference = *reference;
    return p;
}

} // namespace vitrine::pipeline::colour
