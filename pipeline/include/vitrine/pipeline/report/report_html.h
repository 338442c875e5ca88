#pragma once
// report.html: the human-readable face of report.json (docs/architecture.md, "Package layout"). A curator opens
// it in any browser: a summary of the figures that matter (distances in mm and as % of the diagonal,
// triangle counts, atlas and bake figures, the with/without-maps evidence), the pictures of every stage,
// and then every field of report.json as nested tables. No script, no external resource: pictures are
// referenced relative to the package folder, so the folder can be copied or zipped as it is.
#include "vitrine/result.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vitrine::pipeline::report {

struct Picture {
    std::string file;    // relative to the package folder, e.g. "pictures/master.png"
    std::string caption; // one line, plain text
    std::string section; // heading it is shown under, e.g. "Master", "Derived", "Maps"
    double scaleMm = 0;  // a deviation picture's colour scale, blue -scaleMm, white 0, red +scaleMm: a colour bar in mm under it; 0: none
};

// A file of the package and its size, for the page's list of files and its links.
struct ReportFile {
    std::string path; // relative to the package folder, '/'-separated
    std::uintmax_t bytes = 0;
};

// The page for a report.json text: at the top a plain verdict (what was made, whether every check
// passed, what to publish, the files with their sizes), then the summary with figures rounded to what
// they mean and each term explained on hover, the pictures, every field, and a list of terms. It reads
// at a phone's width (390 px: tables scroll inside their box, pictures shrink) and prints.
// Error when the text is not a JSON object.
Result<std::string> reportHtml(const std::string& reportJson, const std::vector<Picture>& pictures, const std::vector<ReportFile>& files = {});

// Reads DIR/report.json and writes DIR/report.html atomically, listing `files` (the package's, as
// package::measurePackage found them). Pictures that do not exist are an error (a report must not show
// broken images).
Result<std::filesystem::path> writeReportHtml(const std::filesystem::path& dir, const std::vector<Picture>& pictures,
                                              const std::vector<ReportFile>& files = {});

} // namespace vitrine::pipeline::report
