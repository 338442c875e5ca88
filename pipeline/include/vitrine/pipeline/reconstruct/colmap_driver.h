#pragma once
// Runs COLMAP (https://colmap.github.io, the Debian `colmap` package) as a subprocess: no shell, its own
// process group, a time limit per run (the whole group is killed when it runs over), killed as well when
// the calling process dies (an interrupted run leaves no COLMAP behind), stdin from /dev/null, stdout and
// stderr appended to one log file. A run that fails becomes one clear message
// ("colmap mapper timed out after 300 s (log: ...)"), never a raw log dump and never a hang.
// docs/reconstruct.md describes the options the reconstruction passes.
#include "vitrine/result.h"

#include <filesystem>
#include <string>
#include <vector>

namespace vitrine::pipeline::reconstruct {

struct ColmapSettings {
    // The executable: a bare name is looked up on PATH, a path with a '/' is used as it is.
    std::string binary = "colmap";
    // Worker threads given to every *.num_threads option; -1 lets COLMAP count the host's cores.
    int threads = -1;
    // Default limit for one COLMAP run (the reconstruction sets its own per stage).
    double timeoutSeconds = 600.0;
};

struct ProcessRun {
    int exitCode = 0;      // the process's exit status (0: success)
    double seconds = 0.0;  // wall-clock time
};

// Runs argv[0] with arguments argv[1..] (argv[0] looked up on PATH when it has no '/'), with `extraEnv`
// ("NAME=value") added to this process's environment, output appended to `logFile`. Errors: the program
// is missing or cannot be started, it ran past `timeoutSeconds` (its process group is sent SIGTERM, then
// SIGKILL after 2 s), or it was killed by a signal. A non-zero exit status is not an error here: the
// caller turns it into a message (runColmap does). Call it from a thread that lives until it returns
// (the child's parent-death signal follows the thread that started it).
Result<ProcessRun> runProcess(const std::vector<std::string>& argv, const std::vector<std::string>& extraEnv,
                              const std::filesystem::path& logFile, double timeoutSeconds);

// `colmap SUBCOMMAND ARGS...` with QT_QPA_PLATFORM=offscreen (COLMAP links Qt even when headless).
// Errors, each one line: "colmap is not installed: apt-get install colmap" (or "<path>: no such
// program" for an explicit path), "colmap SUBCOMMAND timed out after N s", "colmap SUBCOMMAND failed
// (exit N): <COLMAP's own error line>", each naming the log.
Result<ProcessRun> runColmap(const ColmapSettings& settings, const std::string& subcommand, const std::vector<std::string>& args,
                             const std::filesystem::path& logFile, double timeoutSeconds);

// The most telling line of a COLMAP log (its last "ERROR"/"Check failed"/"error" line, else its last
// non-empty line), at most 200 characters; "" for an empty or unreadable log. Reads only the log's tail.
std::string lastErrorLine(const std::filesystem::path& logFile);

} // namespace vitrine::pipeline::reconstruct
