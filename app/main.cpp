// `vitrine`: one executable, one subcommand per pipeline stage or viewer mode.
#include "command.h"

#include <algorithm>
#include <cstdio>
#include <exception>

namespace vitrine::app {

static std::vector<Command>& table() {
    static std::vector<Command> t;
    return t;
}
void registerCommand(const Command& command) { table().push_back(command); }
const std::vector<Command>& commands() { return table(); }

} // namespace vitrine::app

static void printHelp() {
    std::printf("vitrine: museum artefacts from scans and photographs to measured, light 3D models\n\n"
                "usage: vitrine COMMAND [ARGS]   (vitrine COMMAND --help for details)\n\ncommands:\n");
    auto cmds = vitrine::app::commands();
    std::sort(cmds.begin(), cmds.end(), [](auto& a, auto& b) { return a.name < b.name; });
    for (const auto& c : cmds) std::printf("  %-10.*s %.*s\n", int(c.name.size()), c.name.data(), int(c.summary.size()), c.summary.data());
}

int main(int argc, char** argv) {
    using namespace vitrine::app;
    if (argc < 2 || std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h") {
        printHelp();
        return argc < 2 ? kExitUsage : kExitOk;
    }
    const std::string_view name = argv[1];
    for (const auto& c : commands()) {
        if (c.name != name) continue;
        std::vector<std::string> args(argv + 2, argv + argc);
        if (std::find(args.begin(), args.end(), "--help") != args.end()) {
            std::printf("%.*s", int(c.usage.size()), c.usage.data());
            return kExitOk;
        }
        try {
            return c.run(args);
        } catch (const std::exception& e) { // last line of defence: a bug, not bad input
            std::fprintf(stderr, "vitrine %s: internal error: %s\n", argv[1], e.what());
            return 3;
        }
    }
    std::fprintf(stderr, "vitrine: unknown command '%s' (see vitrine --help)\n", argv[1]);
    return kExitUsage;
}
