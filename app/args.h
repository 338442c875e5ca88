#pragma once
// A small, strict command-line parser: unknown flags, missing values and malformed numbers are
// errors with a message, never ignored.
#include "vitrine/result.h"

#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace vitrine::app {

struct OptionSpec {
    std::string name;      // with dashes: "--out"
    bool takesValue = true; // false for switches such as "--kiosk"
    bool repeatable = false;
};

class ParsedArgs {
public:
    std::vector<std::string> positional;
    std::map<std::string, std::vector<std::string>> options;

    bool has(const std::string& name) const { return options.count(name) != 0; }
    std::optional<std::string> get(const std::string& name) const;
    std::vector<std::string> all(const std::string& name) const;
};

// Accepts "--name value" and "--name=value". "--help"/"-h" is recorded as the switch "--help".
Result<ParsedArgs> parseArgs(std::span<const std::string> args, std::span<const OptionSpec> spec);

// Number parsing that rejects trailing junk, NaN and infinities; `what` names the value in messages.
Result<double> parseNumber(const std::string& text, const std::string& what);
Result<int> parseInt(const std::string& text, const std::string& what);
// The same, also refusing values outside [lo, hi] with a message that states the range.
Result<double> parseNumber(const std::string& text, const std::string& what, double lo, double hi);
Result<int> parseInt(const std::string& text, const std::string& what, int lo, int hi);
// "1,2,3" -> {1,2,3}; `count` > 0 requires exactly that many values.
Result<std::vector<double>> parseNumberList(const std::string& text, const std::string& what, size_t count = 0);
// Splits on a separator; keeps empty fields.
std::vector<std::string> split(const std::string& text, char separator);

} // namespace vitrine::app
