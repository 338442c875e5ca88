// Every subcommand that writes a folder applies the output-folder rules before any work, and a SIGKILL at
// any point of `vitrine process` leaves an earlier package as it was and no partial one under its name.
#include "meshes.h"
#include "testsupport.h"

#include "vitrine/ply_writer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>

extern char** environ;

namespace vitrine {
namespace {

namespace fs = std::filesystem;

std::string q(const fs::path& p) {
    std::string s(1, '\'');
    return s.append(p.string()).append(1, '\'');
}
int vitrine(const std::string& args, std::string* out) { return test::runCommand(q(test::vitrineBinary()).append(" ").append(args), out); }

// A 40 mm sphere of 1,280 triangles: a scan that processes in seconds.
void writeSphereScan(const fs::path& path) {
    const auto sphere = test::icosphereMesh(40.0, 3);
    asset::Primitive p;
    for (const auto& v : sphere.positions) p.positions.push_back(glm::vec3(v));
    for (const auto& f : sphere.faces) p.indices.insert(p.indices.end(), f.begin(), f.end());
    ASSERT_TRUE(writePly(path, p));
}

// Every file below `dir` with its contents.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.is_regular_file()) files[fs::relative(e.path(), dir).generic_string()] = test::readText(e.path());
    return files;
}

std::vector<std::string> names(const fs::path& dir) {
    std::vector<std::string> n;
    for (const auto& e : fs::directory_iterator(dir)) n.push_back(e.path().filename().string());
    std::sort(n.begin(), n.end());
    return n;
}

TEST(OutputCli, processRefusesTheFolderThatHoldsTheScan) {
    // The reported data loss: `process scan --out myscans` run on the folder holding the scan and a photo.
    const fs::path root = test::scratchDir("cli_myscans");
    writeSphereScan(root / "myscans" / "scan.ply");
    test::writeText(root / "myscans" / "photo.jpg", "a photo");
    const auto before = snapshot(root / "myscans");
    std::string log;
    EXPECT_EQ(vitrine("process " + q(root / "myscans" / "scan.ply") + " --out " + q(root / "myscans"), &log), 2) << log;
    EXPECT_NE(log.find("holds the input"), std::string::npos) << log;
    EXPECT_EQ(snapshot(root / "myscans"), before);
    EXPECT_EQ(names(root), std::vector<std::string>{"myscans"});
}

TEST(OutputCli, everyFolderWriterRefusesAFileAndAForeignFolderBeforeAnyWork) {
    const fs::path root = test::scratchDir("cli_refuse");
    writeSphereScan(root / "scan.ply");
    test::writeText(root / "notes.txt", "my notes");
    test::writeText(root / "mine" / "letter.txt", "my letter");
    for (const std::string cmd : {"process", "master", "derive"}) {
        for (const char* out : {"notes.txt", "mine"}) {
            std::string log;
            const auto t0 = std::chrono::steady_clock::now();
            EXPECT_EQ(vitrine(cmd + " " + q(root / "scan.ply") + " --out " + q(root / out), &log), 2) << cmd << " " << out << "\n" << log;
            // Refused up front: no stage ran (their progress lines start with '[').
            EXPECT_EQ(log.find("["), std::string::npos) << cmd << " " << out << " worked before refusing:\n" << log;
            EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
        }
    }
    std::string log;
    EXPECT_EQ(vitrine("bake " + q(root / "scan.ply") + " " + q(root / "scan.ply") + " --out " + q(root / "mine"), &log), 2) << log;
    EXPECT_EQ(test::readText(root / "notes.txt"), "my notes");
    EXPECT_EQ(snapshot(root / "mine"), (std::map<std::string, std::string>{{"letter.txt", "my letter"}}));
    EXPECT_EQ(names(root), (std::vector<std::string>{"mine", "notes.txt", "scan.ply"}));
}

TEST(OutputCli, fileWritersRefuseAFolderAndTheirOwnInput) {
    const fs::path root = test::scratchDir("cli_files");
    fs::create_directories(root / "shots.png");
    test::writeText(root / "shots.png" / "keep.txt", "keep");
    test::writeText(root / "model.png", "not really a model");
    std::string log;
    EXPECT_EQ(vitrine("render " + q(root / "model.png") + " --out " + q(root / "shots.png"), &log), 2) << log;
    EXPECT_NE(log.find("is a folder"), std::string::npos) << log;
    EXPECT_EQ(vitrine("render " + q(root / "model.png") + " --out " + q(root / "model.png"), &log), 2) << log;
    EXPECT_NE(log.find("is the input itself"), std::string::npos) << log;
    EXPECT_EQ(test::readText(root / "model.png"), "not really a model");
    EXPECT_EQ(vitrine("color calibrate " + q(root / "model.png") + " --out " + q(root / "model.png"), &log), 2) << log;
    EXPECT_EQ(test::readText(root / "model.png"), "not really a model");
    EXPECT_EQ(test::readText(root / "shots.png" / "keep.txt"), "keep");
}

TEST(OutputCli, stagesWriteIntoOnePackageAndMayReplaceIt) {
    const fs::path root = test::scratchDir("cli_stages");
    writeSphereScan(root / "scan.ply");
    const fs::path pkg = root / "pkg";
    std::string log;
    ASSERT_EQ(vitrine("master " + q(root / "scan.ply") + " --out " + q(pkg), &log), 0) << log;
    ASSERT_EQ(vitrine("derive " + q(pkg / "master.glb") + " --lod low:300 --out " + q(pkg), &log), 0) << log;
    ASSERT_EQ(vitrine("bake " + q(pkg / "master.glb") + " " + q(pkg / "derived" / "low.glb") + " --size 64 --out " + q(pkg), &log), 0) << log;
    EXPECT_TRUE(fs::exists(pkg / "textures" / "low_diffuse.png"));
    // The package holds only what the stages wrote, so a later master run may replace it whole.
    ASSERT_EQ(vitrine("master " + q(root / "scan.ply") + " --out " + q(pkg), &log), 0) << log;
    EXPECT_FALSE(fs::exists(pkg / "textures"));
    EXPECT_TRUE(fs::exists(pkg / "master.glb"));
    EXPECT_EQ(names(root), (std::vector<std::string>{"pkg", "scan.ply"}));
}

// Starts `vitrine ARGS...` and returns its pid.
pid_t spawnVitrine(const std::vector<std::string>& args) {
    std::vector<std::string> argv{test::vitrineBinary().string()};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> c;
    for (auto& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, c[0], &fa, nullptr, c.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    return rc == 0 ? pid : -1;
}

TEST(OutputCli, sigkillAtAnyPointOfProcessLeavesTheEarlierPackage) {
    const fs::path root = test::scratchDir("cli_kill");
    writeSphereScan(root / "scan.ply");
    const fs::path pkg = root / "pkg";
    const std::vector<std::string> args{"process", (root / "scan.ply").string(), "--out", pkg.string(), "--picture-size", "64",
                                        "--lod", "low:400"};
    std::string log;
    ASSERT_EQ(vitrine("process " + q(root / "scan.ply") + " --out " + q(pkg) + " --picture-size 64 --lod low:400", &log), 0) << log;
    const auto earlier = snapshot(pkg);
    ASSERT_TRUE(earlier.count("report.html"));

    // Each point is the first appearance of a file in the run's staging folder: the master written, the
    // derived model, its maps, the pictures of the textured model (the last stage before the report).
    for (const std::string point : {"master.glb", "derived/low.glb", "textures/low_diffuse.png", "pictures/low_maps.png"}) {
        const pid_t pid = spawnVitrine(args);
        ASSERT_GT(pid, 0);
        const fs::path staging = root / (".pkg.partial-" + std::to_string(pid));
        bool hit = false;
        for (int i = 0; i < 60000 && !hit; ++i) {
            hit = fs::exists(staging / point);
            if (!hit) {
                int status = 0;
                ASSERT_EQ(waitpid(pid, &status, WNOHANG), 0) << "the run ended before " << point << " appeared";
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
        }
        ASSERT_TRUE(hit) << point << " never appeared in " << staging;
        kill(pid, SIGKILL);
        int status = 0;
        waitpid(pid, &status, 0);
        ASSERT_TRUE(WIFSIGNALED(status)) << point;
        EXPECT_EQ(snapshot(pkg), earlier) << "killed at " << point;
    }
    // The next run cleans up what the killed ones left, and publishes.
    ASSERT_EQ(vitrine("process " + q(root / "scan.ply") + " --out " + q(pkg) + " --picture-size 64 --lod low:400", &log), 0) << log;
    EXPECT_EQ(names(root), (std::vector<std::string>{"pkg", "scan.ply"}));
}

} // namespace
} // namespace vitrine
