// `vitrine report PACKAGE --pdf OUT.pdf` (issue 17 part 1): a package's page printed to a PDF through
// headless Chromium; the PDF never inside the package; bad input exits 2 naming the file.
#include "testsupport.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace {

namespace fs = std::filesystem;
using vitrine::test::readText;
using vitrine::test::writeText;

int runVitrine(const std::string& args, std::string* out) {
    return vitrine::test::runCommand(vitrine::test::vitrineBinary().string() + " " + args, out);
}

TEST(ReportCli, printsThePackagesPageToAPdfOutsideIt) {
    const fs::path dir = vitrine::test::scratchDir("report_cli");
    fs::create_directories(dir / "pkg");
    writeText(dir / "pkg/report.html", "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><style>@media print{h1{color:black}}</style></head>"
                                       "<body><h1>Vitrine report: bust.ply</h1><p>Every check passed.</p></body></html>\n");
    std::string out;
    ASSERT_EQ(runVitrine("report '" + (dir / "pkg").string() + "' --pdf '" + (dir / "bust.pdf").string() + "'", &out), 0) << out;
    const std::string pdf = readText(dir / "bust.pdf");
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
    EXPECT_GT(pdf.size(), 1000u);
    // Nothing left beside it: no temporary file, log or browser profile.
    size_t entries = 0;
    for (const auto& e : fs::directory_iterator(dir)) entries += e.path().filename() != "pkg";
    EXPECT_EQ(entries, 1u);

    // Inside the package: refused before anything is written.
    EXPECT_EQ(runVitrine("report '" + (dir / "pkg").string() + "' --pdf '" + (dir / "pkg/bust.pdf").string() + "'", &out), 2);
    EXPECT_NE(out.find("inside the package"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir / "pkg/bust.pdf"));
    // No page, no --pdf, no folder.
    fs::create_directories(dir / "empty");
    EXPECT_EQ(runVitrine("report '" + (dir / "empty").string() + "' --pdf '" + (dir / "e.pdf").string() + "'", &out), 2);
    EXPECT_NE(out.find("report.html: no such page"), std::string::npos) << out;
    EXPECT_EQ(runVitrine("report '" + (dir / "pkg").string() + "'", &out), 2);
    EXPECT_NE(out.find("--pdf OUT.pdf is required"), std::string::npos) << out;
    EXPECT_EQ(runVitrine("report '" + (dir / "nowhere").string() + "' --pdf x.pdf", &out), 2);
    EXPECT_NE(out.find("nowhere: not a folder"), std::string::npos) << out;
    // Without Chromium on PATH: the message says what to install, and how to print without it.
    EXPECT_EQ(vitrine::test::runCommand("PATH=/nonexistent " + vitrine::test::vitrineBinary().string() + " report '" + (dir / "pkg").string() +
                                            "' --pdf '" + (dir / "b2.pdf").string() + "'",
                                        &out),
              2);
    EXPECT_NE(out.find("chromium is not installed (apt-get install chromium)"), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir / "b2.pdf"));
}

} // namespace
