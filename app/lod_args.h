#pragma once
// `--lod NAME:N,...` shared by `vitrine derive` and `vitrine process`.
#include "vitrine/pipeline/derive/derive.h"
#include "vitrine/result.h"

#include <string>
#include <vector>

namespace vitrine::app {

// "mid,low:5000" -> {{mid,0},{low,5000}}. N may be omitted for mid, low and quad (their default
// budgets; the level "quad" is quad-dominant, derive.h); names are [A-Za-z0-9_-]+, each at most
// once; N >= 4.
Result<std::vector<pipeline::derive::LodSpec>> parseLodList(const std::string& text);

} // namespace vitrine::app
