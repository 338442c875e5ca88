#pragma once
// The photogrammetry options, shared by `vitrine reconstruct` and `vitrine process PHOTOS...`.
#include "args.h"

#include "vitrine/pipeline/reconstruct/run.h"

#include <string_view>
#include <vector>

namespace vitrine::app {

// Every reconstruction option (not --out, not --sparse-only). The markers' known distance is `scaleOption`:
// --scale in `vitrine reconstruct`, --marker-scale in `vitrine process`, whose --scale is the master's.
std::vector<OptionSpec> reconstructOptions(const std::string& scaleOption = "--scale");
// Their help lines (one block, two-space indented), for `vitrine reconstruct`.
std::string_view reconstructOptionsHelp();
// Sets `s` from the parsed options (the rest of `s` keeps its defaults); errors name the option.
Result<void> parseReconstructOptions(const ParsedArgs& a, pipeline::reconstruct::RunSettings& s, const std::string& scaleOption = "--scale");

} // namespace vitrine::app
