#pragma once
// report.html: the human-readable face of report.json (docs/architecture.md, "Package layout"). A curator opens
// it in any browser: a summary of the figures that matter (distances in mm and as % of the diagonal,
// triangle counts, atlas and bake figures, the with/without-maps evidence), the pictures of every stage,
// and then every field of report.json as nested tables. No script, no external resource: pictures are
// referenced relative to the package folder, so the folder can be copied or zipped as it is.
#include "vitrine/result.h"

#include <filesystem>
#include <string>
#include <vector>

namespace vitrine::pipeline::report {

struct Picture {
    std::string file;    // relative to the package folder, e.g. "pictures/master.png"
    std::string caption; // one line, plain text
    std::string section; // heading it is shown under, e.g. "Master", "Derived", "Maps"
};

// The page for a report.json text. Error when the text is not a JSON object.
Result<std::string> reportHtml(const std::string& reportJson, const std::vector<Picture>& pictures);

// Reads DIR/report.json and writes DIR/report.html atomically. Pictures that do not exist are an error
// (a report must not show broken images).
Result<std::filesystem::path> writeReportHtml(const std::filesystem::path& dir, const std::vector<Picture>& pictures);

} // namespace vitrine::pipeline::report
