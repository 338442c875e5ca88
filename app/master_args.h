#pragma once
// The master stage's options, shared by `vitrine master` and `vitrine process`.
#include "args.h"

#include "vitrine/pipeline/master/master.h"

#include <string_view>
#include <vector>

namespace vitrine::app {

// Every master option (not --out).
const std::vector<OptionSpec>& masterOptions();
// Their help lines (one block, two-space indented).
std::string_view masterOptionsHelp();
// MasterSettings from parsed arguments; errors name the option.
Result<pipeline::master::MasterSettings> parseMasterSettings(const ParsedArgs& a);

} // namespace vitrine::app
