#pragma once
// The `vitrine` subcommand table. Each cmd_*.cpp registers one subcommand with a static Registrar,
// so adding a subcommand touches no shared file. A subcommand only parses its arguments into a
// stage's Settings, calls the library and maps the result to an exit code.
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vitrine::app {

// CLI exit codes (docs/architecture.md, "Errors and exit codes").
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1; // a diff, a validation or a quality check failed
inline constexpr int kExitUsage = 2;       // usage or input error

struct Command {
    std::string_view name;    // e.g. "render"
    std::string_view summary; // one line for `vitrine --help`
    std::string_view usage;   // full help text for `vitrine NAME --help`
    int (*run)(std::span<const std::string> args);
};

void registerCommand(const Command& command);
const std::vector<Command>& commands();

struct Registrar {
    explicit Registrar(const Command& command) { registerCommand(command); }
};

} // namespace vitrine::app
