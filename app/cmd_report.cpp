// `vitrine report PACKAGE --pdf OUT.pdf`: a package's report.html as a PDF (pipeline/report/report_pdf.h).
#include "args.h"
#include "command.h"

#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/pipeline/report/report_pdf.h"

#include <cstdio>

namespace vitrine::app {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kUsage = R"(usage: vitrine report PACKAGE --pdf OUT.pdf

Prints PACKAGE/report.html (the page `vitrine process` writes) to OUT.pdf through headless Chromium
(Debian's chromium package), laid out by the page's print stylesheet. OUT.pdf must lie outside the
package: a package holds only what Vitrine made in it. Without Chromium, open report.html in any
browser and print it.

Exit codes: 0 printed, 2 bad arguments or input (no report.html, no Chromium, Chromium failing).
)";

int run(std::span<const std::string> args) {
    const std::vector<OptionSpec> spec{{"--pdf"}};
    auto parsed = parseArgs(args, spec);
    auto fail = [](const std::string& m) {
        std::fprintf(stderr, "vitrine report: %s\n", m.c_str());
        return kExitUsage;
    };
    if (!parsed) return fail(parsed.message());
    if (parsed->positional.size() != 1) return fail("expected exactly one PACKAGE folder (see vitrine report --help)");
    const auto pdf = parsed->get("--pdf");
    if (!pdf) return fail("--pdf OUT.pdf is required (the page itself is PACKAGE/report.html)");
    const fs::path package = parsed->positional[0], out = *pdf;
    std::error_code ec;
    if (!fs::is_directory(package, ec)) return fail(package.string() + ": not a folder");
    if (pipeline::package::isWithin(pipeline::package::resolvedPath(out), pipeline::package::resolvedPath(package)))
        return fail(out.string() + ": inside the package " + package.string() + "; write the PDF outside it");
    if (auto r = pipeline::report::printReportPdf(package / "report.html", out); !r) return fail(r.message());
    std::printf("wrote %s\n", out.string().c_str());
    return kExitOk;
}

const Registrar kRegistrar{{"report", "a package's report.html printed to PDF (headless Chromium)", kUsage, run}};

} // namespace
} // namespace vitrine::app
