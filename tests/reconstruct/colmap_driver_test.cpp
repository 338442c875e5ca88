// The COLMAP driver with fake programs (shell scripts written here): a missing program, a time-out that
// must kill the whole process group, a failure whose message is COLMAP's own error line, a crash, and the
// environment and log a real run gets.
#include "testsupport.h"

#include "vitrine/pipeline/reconstruct/colmap_driver.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace vitrine::test {
namespace {

namespace rc = pipeline::reconstruct;
namespace fs = std::filesystem;

fs::path fakeProgram(const fs::path& dir, const std::string& name, const std::string& body) {
    const fs::path p = dir / name;
    writeText(p, "#!/bin/sh\n" + body + "\n");
    fs::permissions(p, fs::perms::owner_all);
    return p;
}

TEST(ColmapDriver, MissingProgramIsNamed) {
    const auto dir = scratchDir("driver_missing");
    rc::ColmapSettings s;
    s.binary = (dir / "no-such-colmap").string();
    auto r = rc::runColmap(s, "mapper", {}, dir / "log.txt", 10);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("no-such-colmap: no such program"), std::string::npos) << r.message();
    EXPECT_NE(r.message().find("apt-get install colmap"), std::string::npos) << r.message();
}

TEST(ColmapDriver, ColmapNotOnPathSaysHowToInstallIt) {
    const auto dir = scratchDir("driver_not_installed");
    const std::string oldPath = std::getenv("PATH") ? std::getenv("PATH") : "";
    setenv("PATH", dir.c_str(), 1); // an empty folder: no colmap there
    auto r = rc::runColmap({}, "feature_extractor", {}, dir / "log.txt", 10);
    setenv("PATH", oldPath.c_str(), 1);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.message(), "colmap is not installed: apt-get install colmap");
}

TEST(ColmapDriver, TimeOutKillsTheProcessGroup) {
    const auto dir = scratchDir("driver_timeout");
    // The fake starts a child that would outlive it (and write a file after 3 s), then hangs.
    const auto prog = fakeProgram(dir, "colmap", "sleep 30 &\necho $! > " + (dir / "child.pid").string() + "\n(sleep 3; touch " +
                                                     (dir / "late").string() + ") &\nsleep 30");
    rc::ColmapSettings s;
    s.binary = prog.string();
    const auto t0 = std::chrono::steady_clock::now();
    auto r = rc::runColmap(s, "exhaustive_matcher", {}, dir / "log.txt", 1.0);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("colmap exhaustive_matcher timed out after 1 s"), std::string::npos) << r.message();
    EXPECT_LT(seconds, 4.0) << "the time limit was not enforced";
    const std::string pidText = readText(dir / "child.pid");
    ASSERT_FALSE(pidText.empty());
    const pid_t child = pid_t(std::stol(pidText));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    // Dead: gone, or a zombie waiting for whoever adopted it to reap it.
    const std::string stat = readText("/proc/" + std::to_string(child) + "/stat");
    const size_t paren = stat.rfind(')');
    const char state = paren != std::string::npos && paren + 2 < stat.size() ? stat[paren + 2] : 'X';
    EXPECT_TRUE(state == 'Z' || state == 'X') << "the fake's child (pid " << child << ") survived the time-out in state " << state;
    std::this_thread::sleep_for(std::chrono::seconds(3));
    EXPECT_FALSE(fs::exists(dir / "late")) << "a grandchild kept running after the time-out";
}

TEST(ColmapDriver, ChildDiesWithItsParent) {
    // A helper process runs the fake and is killed with SIGKILL (no chance to clean up): the fake must
    // not keep running.
    const auto dir = scratchDir("driver_orphan");
    const auto prog = fakeProgram(dir, "colmap", "echo $$ > " + (dir / "fake.pid").string() + "\nsleep 30");
    const pid_t helper = ::fork();
    ASSERT_GE(helper, 0);
    if (helper == 0) {
        rc::ColmapSettings s;
        s.binary = prog.string();
        (void)rc::runColmap(s, "mapper", {}, dir / "log.txt", 60);
        ::_exit(0);
    }
    for (int i = 0; i < 100 && readText(dir / "fake.pid").empty(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const std::string pidText = readText(dir / "fake.pid");
    ASSERT_FALSE(pidText.empty()) << "the fake did not start";
    ::kill(helper, SIGKILL);
    int status;
    ::waitpid(helper, &status, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const std::string stat = readText("/proc/" + std::to_string(std::stol(pidText)) + "/stat");
    const size_t paren = stat.rfind(')');
    const char state = paren != std::string::npos && paren + 2 < stat.size() ? stat[paren + 2] : 'X';
    EXPECT_TRUE(state == 'Z' || state == 'X') << "the fake outlived the process that ran it (state " << state << ")";
}

TEST(ColmapDriver, FailureReportsColmapsOwnErrorLineNotTheLog) {
    const auto dir = scratchDir("driver_fail");
    const auto prog = fakeProgram(dir, "colmap",
                                  "i=0; while [ $i -lt 500 ]; do echo \"I1222 01:02:03.000 1 mapper.cc:1] progress line $i\"; i=$((i+1)); done\n"
                                  "echo 'F1222 01:02:04.000 1 reconstruction.cc:77] Check failed: existing_image_ids.count(image_id) > 0' >&2\n"
                                  "echo '*** Check failure stack trace: ***' >&2\nexit 1");
    rc::ColmapSettings s;
    s.binary = prog.string();
    auto r = rc::runColmap(s, "mapper", {"--a", "b"}, dir / "log.txt", 10);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("colmap mapper failed (exit 1): Check failed: existing_image_ids.count(image_id) > 0"), std::string::npos) << r.message();
    EXPECT_EQ(r.message().find("progress line"), std::string::npos) << "the message dumps the log: " << r.message();
    EXPECT_LT(r.message().size(), 400u) << r.message();
    // Everything went to the log, after a header naming the command.
    const std::string log = readText(dir / "log.txt");
    EXPECT_NE(log.find("==== colmap mapper --a b"), std::string::npos);
    EXPECT_NE(log.find("progress line 499"), std::string::npos);
}

TEST(ColmapDriver, CrashIsReportedWithTheSignal) {
    const auto dir = scratchDir("driver_crash");
    const auto prog = fakeProgram(dir, "colmap", "kill -SEGV $$");
    rc::ColmapSettings s;
    s.binary = prog.string();
    auto r = rc::runColmap(s, "stereo_fusion", {}, dir / "log.txt", 10);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.message().find("colmap stereo_fusion crashed: killed by signal 11"), std::string::npos) << r.message();
}

TEST(ColmapDriver, RunGetsHeadlessQtArgumentsAndNoStdin) {
    const auto dir = scratchDir("driver_ok");
    const auto prog = fakeProgram(dir, "colmap", "echo \"qt=$QT_QPA_PLATFORM args=$*\"\nif read line; then echo stdin-had-data; else echo stdin-empty; fi");
    rc::ColmapSettings s;
    s.binary = prog.string();
    auto r = rc::runColmap(s, "model_converter", {"--output_type", "TXT"}, dir / "log.txt", 10);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->exitCode, 0);
    EXPECT_GE(r->seconds, 0.0);
    const std::string log = readText(dir / "log.txt");
    EXPECT_NE(log.find("qt=offscreen args=model_converter --output_type TXT"), std::string::npos) << log;
    EXPECT_NE(log.find("stdin-empty"), std::string::npos) << log;
}

TEST(ColmapDriver, RealColmapAnswers) {
    // The Debian package is a dependency (scripts/setup.sh): fail, not skip, when it is missing.
    const auto dir = scratchDir("driver_real");
    auto r = rc::runColmap({}, "help", {}, dir / "log.txt", 60);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_NE(readText(dir / "log.txt").find("COLMAP 3."), std::string::npos);
}

} // namespace
} // namespace vitrine::test
