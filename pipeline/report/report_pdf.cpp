// report.html to PDF through headless Chromium (report_pdf.h).
#include "vitrine/pipeline/report/report_pdf.h"

#include "vitrine/atomic_file.h"
#include "vitrine/pipeline/reconstruct/colmap_driver.h"

#include <unistd.h>

namespace vitrine::pipeline::report {

namespace fs = std::filesystem;

Result<void> printReportPdf(const fs::path& html, const fs::path& pdf, double timeoutSeconds) {
    std::error_code ec;
    if (!fs::is_regular_file(html, ec)) return makeError(html.string() + ": no such page (a package's report.html)");
    const fs::path page = fs::absolute(html, ec);
    const fs::path dir = pdf.parent_path().empty() ? fs::path(".") : pdf.parent_path();
    if (!fs::is_directory(dir, ec)) return makeError(pdf.string() + ": its folder does not exist");
    const std::string tag = ".partial-" + std::to_string(::getpid());
    const fs::path tmp = dir / ("." + pdf.filename().string() + tag), log = dir / ("." + pdf.filename().string() + tag + ".log");
    const fs::path profile = dir / ("." + pdf.filename().string() + tag + ".profile");
    auto cleanup = [&] {
        fs::remove(tmp, ec), fs::remove(log, ec), fs::remove_all(profile, ec);
    };
    // --no-sandbox: the pipeline may run as root (CI, a museum's one-user machine), where Chromium's
    // sandbox refuses to start; the page is our own, with no script. A profile of its own, removed after.
    auto run = reconstruct::runProcess({"chromium", "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--no-pdf-header-footer",
                                        "--user-data-dir=" + profile.string(), "--print-to-pdf=" + fs::absolute(tmp, ec).string(),
                                        "file://" + page.string()},
                                       {}, log, timeoutSeconds);
    if (!run) {
        const std::string m = run.message();
        cleanup();
        if (m.find("no such program") != std::string::npos)
            return makeError("chromium is not installed (apt-get install chromium), so " + html.string() +
                             " cannot be printed here: open it in a browser and print it (the page has a print stylesheet)");
        return makeError("chromium, printing " + html.string() + ": " + m);
    }
    auto bytes = readFile(tmp, size_t(512) << 20);
    if (run->exitCode != 0 || !bytes || bytes->size() < 5 || std::string(bytes->data(), 5) != "%PDF-") {
        cleanup();
        return makeError("chromium did not print " + html.string() + " (exit " + std::to_string(run->exitCode) + ")");
    }
    fs::rename(tmp, pdf, ec);
    if (ec) {
        cleanup();
        return makeError(pdf.string() + ": cannot write it: " + ec.message());
    }
    cleanup();
    return {};
}

} // namespace vitrine::pipeline::report
