#pragma once
// What the geometry benchmarks share (bench/decimate, bench/quad): the dense input they are run on and
// their clocks. Header-only; not a CMake target of its own.
#include "vitrine/pipeline/master/tri_mesh.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <unordered_map>

namespace vitrine::bench {

// 1-to-4 midpoint subdivision: the same surface, four times denser (colours averaged when present).
inline pipeline::master::TriMesh subdivideMidpoints(const pipeline::master::TriMesh& m) {
    pipeline::master::TriMesh out;
    out.positions = m.positions;
    out.colors = m.colors;
    std::unordered_map<std::uint64_t, std::uint32_t> mid;
    mid.reserve(m.faces.size() * 2);
    auto mp = [&](std::uint32_t a, std::uint32_t b) {
        const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
        auto [it, fresh] = mid.try_emplace(key, std::uint32_t(out.positions.size()));
        if (fresh) {
            out.positions.push_back(0.5 * (m.positions[a] + m.positions[b]));
            if (m.hasColors()) out.colors.push_back(0.5f * (m.colors[a] + m.colors[b]));
        }
        return it->second;
    };
    out.faces.reserve(m.faces.size() * 4);
    for (auto [a, b, c] : m.faces) {
        const auto ab = mp(a, b), bc = mp(b, c), ca = mp(c, a);
        out.faces.push_back({a, ab, ca}), out.faces.push_back({b, bc, ab}), out.faces.push_back({c, ca, bc}), out.faces.push_back({ab, bc, ca});
    }
    return out;
}

inline double wallSeconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// CPU time of the whole process, all threads: the bench machine is shared, so wall time alone varies with
// the neighbours' load, and the stages under test run on TBB.
inline double cpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

} // namespace vitrine::bench
