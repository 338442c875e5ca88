#pragma once
// Progress of a long stage, reported to the caller (the CLI prints it; tests ignore it).
#include <functional>
#include <string_view>

namespace vitrine::pipeline {

// stage: e.g. "remesh"; fraction in [0,1]. May be called from worker threads; keep it cheap.
using ProgressFn = std::function<void(std::string_view stage, double fraction)>;

// A ProgressFn that prints "stage  42%" to stderr at most every 5 % per stage.
ProgressFn stderrProgress();

} // namespace vitrine::pipeline
