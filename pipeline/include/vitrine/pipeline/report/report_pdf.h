#pragma once
// report.html as a PDF, through Debian's headless Chromium (`chromium --print-to-pdf`) when it is
// installed; the page's print stylesheet (report_html.h) lays it out. Without Chromium the page prints
// from any browser.
#include "vitrine/result.h"

#include <filesystem>

namespace vitrine::pipeline::report {

// Prints `html` (a report.html) to `pdf`, written under a temporary name beside it and renamed when
// complete. Errors, each naming the file: no such page, chromium not installed (with the package to
// install and the browser's print as the way round), Chromium failing or taking over `timeoutSeconds`,
// or what it wrote not being a PDF.
Result<void> printReportPdf(const std::filesystem::path& html, const std::filesystem::path& pdf, double timeoutSeconds = 120);

} // namespace vitrine::pipeline::report
