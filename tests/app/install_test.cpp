// `cmake --install` (cmake/Install.cmake) into a scratch prefix: the installed program runs from another
// folder with nothing of the source or build tree (its shaders and ColorChecker reference are compiled in),
// and the reference data and docs are installed beside it. No .deb is built or installed here.
#include "testsupport.h"

#include <gtest/gtest.h>

namespace fs = std::filesystem;

namespace {

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

} // namespace

TEST(Install, theInstalledProgramRunsFromItsPrefix) {
    const fs::path dir = vitrine::test::scratchDir("install");
    const fs::path prefix = dir / "prefix", elsewhere = dir / "elsewhere";
    fs::create_directories(elsewhere);
    std::string out;
    ASSERT_EQ(vitrine::test::runCommand(quoted(VITRINE_CMAKE_COMMAND) + " --install " + quoted(VITRINE_BUILD_DIR) + " --prefix " + quoted(prefix), &out), 0)
        << out;
    const fs::path bin = prefix / "bin" / "vitrine";
    for (const fs::path& f : {bin, prefix / "share/vitrine/colour/colorchecker_refs.csv", prefix / "share/vitrine/colour/README.md",
                              prefix / "share/doc/vitrine/README.md", prefix / "share/doc/vitrine/install.md"})
        EXPECT_TRUE(fs::is_regular_file(f)) << f << " not installed\n" << out;
    const std::string run = "cd " + quoted(elsewhere) + " && " + quoted(bin);
    ASSERT_EQ(vitrine::test::runCommand(run + " --version", &out), 0) << out;
    EXPECT_EQ(out.rfind(std::string("vitrine ") + VITRINE_PROJECT_VERSION, 0), 0u) << out;
    ASSERT_EQ(vitrine::test::runCommand(run + " color --help", &out), 0) << out;
    EXPECT_NE(out.find("--reference-file"), std::string::npos) << out;
    // The installed reference data is the file --reference-file takes.
    ASSERT_EQ(vitrine::test::runCommand(run + " color calibrate missing.png --out p.json --reference-file " +
                                            quoted(prefix / "share/vitrine/colour/colorchecker_refs.csv"), &out), 2) << out;
    EXPECT_NE(out.find("missing.png"), std::string::npos) << out;
}
