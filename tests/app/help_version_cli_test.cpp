// `vitrine --version` and `vitrine help [COMMAND]` (issue 17): the version CMake's project() names, the
// command list and one command's usage with exit 0, and an unknown command named with exit 2.
#include "testsupport.h"

#include <gtest/gtest.h>

namespace {

int runVitrine(const std::string& args, std::string* out) {
    return vitrine::test::runCommand(vitrine::test::vitrineBinary().string() + " " + args, out);
}

} // namespace

TEST(HelpVersionCli, versionNamesTheProjectVersion) {
    std::string out;
    ASSERT_EQ(runVitrine("--version", &out), 0) << out;
    EXPECT_EQ(out.rfind(std::string("vitrine ") + VITRINE_PROJECT_VERSION, 0), 0u) << out;
    EXPECT_EQ(out.find('\n'), out.size() - 1) << "one line: " << out;
}

TEST(HelpVersionCli, helpListsTheCommandsAsDashDashHelpDoes) {
    std::string help, dashHelp;
    ASSERT_EQ(runVitrine("help", &help), 0) << help;
    ASSERT_EQ(runVitrine("--help", &dashHelp), 0) << dashHelp;
    EXPECT_EQ(help, dashHelp);
    for (const char* name : {"process", "color", "view", "render"}) EXPECT_NE(help.find(std::string("  ") + name + " "), std::string::npos) << name;
}

TEST(HelpVersionCli, helpCommandPrintsThatCommandsUsage) {
    std::string help, dashHelp;
    ASSERT_EQ(runVitrine("help process", &help), 0) << help;
    ASSERT_EQ(runVitrine("process --help", &dashHelp), 0) << dashHelp;
    EXPECT_EQ(help, dashHelp);
    EXPECT_NE(help.find("vitrine process"), std::string::npos) << help;
}

TEST(HelpVersionCli, helpOfAnUnknownCommandIsAUsageErrorNamingIt) {
    std::string out;
    EXPECT_EQ(runVitrine("help frobnicate", &out), 2) << out;
    EXPECT_NE(out.find("unknown command 'frobnicate'"), std::string::npos) << out;
    EXPECT_EQ(runVitrine("help process view", &out), 2) << out;
    EXPECT_NE(out.find("at most one COMMAND"), std::string::npos) << out;
}
