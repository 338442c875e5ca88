#pragma once
// What the geometry benchmarks share (bench/decimate, bench/quad): the dense input they are run on and
// their clocks. Header-only; not a CMake target of its own.
#include "vitrine/pipeline/master/tri_mesh.h"

#include <chrono>
#include <ctime>

namespace vitrine::bench {

// 1-to-4 midpoint subdivision (pipeline/master): the same surface, four times denser.
using pipeline::master::subdivideMidpoints;

inline double wallSeconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// CPU time of the whole process, all threads: the bench machine is shared, so wall time alone varies with
// the neighbours' load, and the stages under test run on TBB.
inline double cpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

} // namespace vitrine::bench
