#include "args.h"

#include "vitrine/checked.h"

#include <charconv>
#include <cmath>

namespace vitrine::app {

std::optional<std::string> ParsedArgs::get(const std::string& name) const {
    auto it = options.find(name);
    if (it == options.end() || it->second.empty()) return std::nullopt;
    return it->second.back();
}

std::vector<std::string> ParsedArgs::all(const std::string& name) const {
    auto it = options.find(name);
    return it == options.end() ? std::vector<std::string>{} : it->second;
}

Result<ParsedArgs> parseArgs(std::span<const std::string> args, std::span<const OptionSpec> spec) {
    ParsedArgs out;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--help" || a == "-h") {
            out.options["--help"];
            continue;
        }
        if (a.size() < 2 || a[0] != '-' || a == "-") {
            out.positional.push_back(a);
            continue;
        }
        std::string name = a, value;
        bool inlineValue = false;
        if (auto eq = a.find('='); eq != std::string::npos) {
            name = a.substr(0, eq);
            value = a.substr(eq + 1);
            inlineValue = true;
        }
        const OptionSpec* s = nullptr;
        for (const auto& o : spec)
            if (o.name == name) s = &o;
        if (!s) return makeError("unknown option '" + name + "'");
        if (!s->repeatable && out.has(name)) return makeError("option '" + name + "' given twice");
        if (s->takesValue) {
            if (!inlineValue) {
                if (i + 1 >= args.size()) return makeError("option '" + name + "' needs a value");
                value = args[++i];
            }
            out.options[name].push_back(value);
        } else {
            if (inlineValue) return makeError("option '" + name + "' takes no value");
            out.options[name];
        }
    }
    return out;
}

Result<double> parseNumber(const std::string& text, const std::string& what) {
    double v = 0;
    const char* end = text.data() + text.size();
    auto [p, ec] = std::from_chars(text.data(), end, v);
    if (text.empty() || ec != std::errc() || p != end || !std::isfinite(v))
        return makeError(what + ": '" + text + "' is not a finite number");
    return v;
}

Result<int> parseInt(const std::string& text, const std::string& what) {
    int v = 0;
    const char* end = text.data() + text.size();
    auto [p, ec] = std::from_chars(text.data(), end, v);
    if (text.empty() || ec != std::errc() || p != end) {
        // from_chars<int> refuses out-of-range text ("1e20", "99999999999") without undefined behaviour;
        // say which it was, so that "--iterations 1e20" reads as a range problem, not a typo.
        double d = 0;
        auto [q, dec] = std::from_chars(text.data(), end, d);
        if (!text.empty() && dec == std::errc() && q == end && std::isfinite(d) && d == std::trunc(d))
            return makeError(what + ": '" + text + "' is out of the integer range");
        return makeError(what + ": '" + text + "' is not an integer");
    }
    return v;
}

Result<double> parseNumber(const std::string& text, const std::string& what, double lo, double hi) {
    auto v = parseNumber(text, what);
    if (!v) return v;
    if (*v < lo || *v > hi)
        return makeError(what + ": " + text + " is outside [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
    return v;
}

Result<int> parseInt(const std::string& text, const std::string& what, int lo, int hi) {
    auto v = parseInt(text, what);
    if (!v) {
        double d = 0; // "1e20": an integer beyond int; say the range rather than "out of the integer range"
        auto [q, ec] = std::from_chars(text.data(), text.data() + text.size(), d);
        if (!text.empty() && ec == std::errc() && q == text.data() + text.size() && std::isfinite(d) && d == std::trunc(d))
            return makeError(what + ": " + text + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return v;
    }
    if (*v < lo || *v > hi)
        return makeError(what + ": " + text + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> out;
    size_t start = 0;
    for (;;) {
        size_t pos = text.find(separator, start);
        out.push_back(text.substr(start, pos - start));
        if (pos == std::string::npos) break;
        start = pos + 1;
    }
    return out;
}

Result<std::vector<double>> parseNumberList(const std::string& text, const std::string& what, size_t count) {
    std::vector<double> out;
    for (const auto& field : split(text, ',')) {
        auto v = parseNumber(field, what);
        if (!v) return v.error();
        out.push_back(*v);
    }
    if (count && out.size() != count)
        return makeError(what + ": expected " + std::to_string(count) + " comma-separated numbers, got '" + text + "'");
    return out;
}

} // namespace vitrine::app
