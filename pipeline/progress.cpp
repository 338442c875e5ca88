#include "vitrine/pipeline/progress.h"

#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace vitrine::pipeline {

ProgressFn stderrProgress() {
    struct State {
        std::mutex mutex;
        std::map<std::string, int> last;
    };
    auto state = std::make_shared<State>();
    return [state](std::string_view stage, double fraction) {
        const int pct = int(fraction * 100.0 + 0.5);
        std::lock_guard lock(state->mutex);
        auto [it, inserted] = state->last.try_emplace(std::string(stage), -100);
        if (pct - it->second < 5 && pct != 100) return;
        if (pct == it->second) return;
        it->second = pct;
        std::fprintf(stderr, "  %-12.*s %3d%%\n", int(stage.size()), stage.data(), pct);
    };
}

} // namespace vitrine::pipeline
