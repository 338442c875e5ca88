#pragma once
// What the geometry benchmarks share (bench/decimate, bench/quad): the dense input they are run on and
// their clocks. Header-only; not a CMake target of its own.
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/master/tri_mesh.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

namespace vitrine::bench {

// The value of option argv[i] (advancing i); a missing one exits with status 2.
inline std::string optionValue(int argc, char** argv, int& i) {
    if (i + 1 >= argc) std::fprintf(stderr, "%s needs a value\n", argv[i]), std::exit(2);
    return argv[++i];
}

// The dense input and its options, shared by the geometry benches: MESH (default: the Stanford bunny
// from tests/node_modules, in metres), --units U, --samples N (deviation samples per surface) and
// --subdivide L (1-to-4 midpoint subdivisions: the same surface, denser; default 2, 69,451 -> 1,111,216
// triangles).
struct DenseInput {
    std::string path = std::string(VITRINE_BENCH_SOURCE_DIR) + "/tests/node_modules/stl-models/objects/bunny.bin.stl";
    double unit = 1000.0; // the bunny file is in metres
    size_t samples = 200000;
    int levels = 2;

    // Takes argv[i] when it is one of the options above (advancing i past its value); false otherwise.
    // A missing value or a unit that is not one exits with status 2.
    bool parse(int argc, char** argv, int& i) {
        const std::string a = argv[i];
        auto next = [&] { return optionValue(argc, argv, i); };
        if (a == "--units") {
            auto u = unitToMm(next());
            if (!u) std::fprintf(stderr, "%s\n", u.message().c_str()), std::exit(2);
            unit = *u;
        } else if (a == "--samples") {
            samples = std::stoul(next());
        } else if (a == "--subdivide") {
            levels = std::stoi(next());
        } else if (!a.empty() && a[0] != '-') {
            path = a;
        } else {
            return false;
        }
        return true;
    }

    // Reads and subdivides the input and prints its "input ..." line (ending with `note`).
    Result<pipeline::master::TriMesh> load(const char* note = "") const {
        MeshReadOptions ro;
        ro.unitToMm = unit;
        auto scene = readScene(path, ro);
        if (!scene) return scene.error();
        auto read = pipeline::master::meshFromScene(*scene);
        if (!read) return read.error();
        pipeline::master::TriMesh input = std::move(*read);
        for (int l = 0; l < levels; ++l) input = pipeline::master::subdivideMidpoints(input);
        std::printf("input %s x%g, subdivided %d times: %zu vertices, %zu triangles, diagonal %.2f mm%s\n", path.c_str(), unit, levels,
                    input.positions.size(), input.faces.size(), pipeline::master::bounds(input).diagonal(), note);
        return input;
    }
};

inline double wallSeconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// CPU time of the whole process, all threads: the bench machine is shared, so wall time alone varies with
// the neighbours' load, and the stages under test run on TBB.
inline double cpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

} // namespace vitrine::bench
