// `vitrine`: one executable, one subcommand per pipeline stage or viewer mode.
#include "args.h"
#include "command.h"
#include "version.h"

#include "vitrine/image.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <new>

namespace vitrine::app {

static std::vector<Command>& table() {
    static std::vector<Command> t;
    return t;
}
void registerCommand(const Command& command) { table().push_back(command); }
const std::vector<Command>& commands() { return table(); }

} // namespace vitrine::app

// --max-megapixels N: every command reads images (photos, glTF/OBJ textures, KTX2 chains, environment
// maps), and the limit is one setting of the image reader (vitrine/image.h), so it is taken here for
// all of them rather than by each command's parser.
static constexpr const char* kMaxMegapixelsHelp =
    "\nevery command also accepts:\n"
    "  --max-megapixels N      refuse images above N megapixels (default 268.4 = 16384 x 16384; at most 1073.7,\n"
    "                          32768 x 32768)\n";

static vitrine::Result<void> takeMaxMegapixels(std::vector<std::string>& args) {
    const std::string name = "--max-megapixels";
    for (size_t i = 0; i < args.size(); ++i) {
        std::string value;
        size_t n = 1;
        if (args[i] == name) {
            if (i + 1 >= args.size()) return vitrine::makeError("option '" + name + "' needs a value");
            value = args[i + 1];
            n = 2;
        } else if (args[i].rfind(name + "=", 0) == 0) {
            value = args[i].substr(name.size() + 1);
        } else {
            continue;
        }
        constexpr double kMaxMegapixels = 32768.0 * 32768.0 / 1e6; // the per-side limit, squared
        auto mp = vitrine::app::parseNumber(value, name, 1e-6, kMaxMegapixels);
        if (!mp) return mp.error();
        vitrine::setMaxImagePixels(std::max<size_t>(1, size_t(*mp * 1e6))); // in range: defined
        args.erase(args.begin() + std::ptrdiff_t(i), args.begin() + std::ptrdiff_t(i + n));
        --i;
    }
    return {};
}

static void printHelp() {
    std::printf("vitrine: museum artefacts from scans and photographs to measured, light 3D models\n\n"
                "usage: vitrine COMMAND [ARGS]   (vitrine help COMMAND, or vitrine COMMAND --help, for details)\n"
                "       vitrine --version\n\ncommands:\n");
    auto cmds = vitrine::app::commands();
    std::sort(cmds.begin(), cmds.end(), [](auto& a, auto& b) { return a.name < b.name; });
    int width = 0; // the summaries start in one column, after the longest name
    for (const auto& c : cmds) width = std::max(width, int(c.name.size()));
    for (const auto& c : cmds)
        std::printf("  %-*.*s  %.*s\n", width, int(c.name.size()), c.name.data(), int(c.summary.size()), c.summary.data());
}

static const vitrine::app::Command* findCommand(std::string_view name) {
    for (const auto& c : vitrine::app::commands())
        if (c.name == name) return &c;
    return nullptr;
}

static int printUsage(const vitrine::app::Command& c) {
    std::printf("%.*s%s", int(c.usage.size()), c.usage.data(), kMaxMegapixelsHelp);
    return vitrine::app::kExitOk;
}

// `vitrine help [COMMAND]`: the command list, or one command's usage (as `vitrine COMMAND --help`).
static int help(int argc, char** argv) {
    using namespace vitrine::app;
    if (argc == 2) {
        printHelp();
        return kExitOk;
    }
    if (argc > 3) {
        std::fprintf(stderr, "vitrine help: expected at most one COMMAND, got %d arguments\n", argc - 2);
        return kExitUsage;
    }
    if (const Command* c = findCommand(argv[2])) return printUsage(*c);
    std::fprintf(stderr, "vitrine help: unknown command '%s' (see vitrine --help)\n", argv[2]);
    return kExitUsage;
}

int main(int argc, char** argv) {
    using namespace vitrine::app;
    if (argc < 2 || std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h") {
        printHelp();
        return argc < 2 ? kExitUsage : kExitOk;
    }
    if (std::string_view(argv[1]) == "--version") {
        std::printf("vitrine %.*s\n", int(versionString().size()), versionString().data());
        return kExitOk;
    }
    if (std::string_view(argv[1]) == "help") return help(argc, argv);
    const std::string_view name = argv[1];
    if (const Command* found = findCommand(name)) {
        const Command& c = *found;
        std::vector<std::string> args(argv + 2, argv + argc);
        if (std::find(args.begin(), args.end(), "--help") != args.end()) return printUsage(c);
        if (auto r = takeMaxMegapixels(args); !r) {
            std::fprintf(stderr, "vitrine %s: %s\n", argv[1], r.message().c_str());
            return kExitUsage;
        }
        try {
            return c.run(args);
        } catch (const std::bad_alloc&) {
            // Every reader bounds its allocations by its input's size or a stated limit (issue 16), so
            // running out of memory means the input, though valid, is too large for this machine: an
            // input error (exit 2), not a bug.
            std::fprintf(stderr, "vitrine %s: out of memory: the input is too large for this machine's memory "
                                 "(try a smaller scan or image, or --max-megapixels for images)\n", argv[1]);
            return kExitUsage;
        } catch (const std::exception& e) { // last line of defence: a bug, not bad input
            std::fprintf(stderr, "vitrine %s: internal error: %s\n", argv[1], e.what());
            return 3;
        }
    }
    std::fprintf(stderr, "vitrine: unknown command '%s' (see vitrine --help)\n", argv[1]);
    return kExitUsage;
}
