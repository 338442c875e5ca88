#pragma once
// Paths and small helpers every test binary shares. The paths come from the environment that
// tests/CMakeLists.txt sets for ctest (VITRINE_SOURCE_DIR, VITRINE_TEST_OUTPUT) or are compiled in.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vitrine::test {

std::filesystem::path sourceDir();      // the repository root
std::filesystem::path sharedDataDir();  // data/colour: the reference colour data (data/colour/README.md)
std::filesystem::path outputDir();      // build/test-output: renders and diffs of failed tests
std::filesystem::path vitrineBinary();  // the built `vitrine` executable
// A file a test reads from an installed package (Debian's assimp-testmodels or python3-skimage, the npm
// packages in tests/node_modules): success when it is a readable regular file, else a failure that names
// the file and the package providing it. Missing test data fails a test; it never passes or skips it.
//   ASSERT_TRUE(test::requireFile(path, "assimp-testmodels"));
::testing::AssertionResult requireFile(const std::filesystem::path& path, const std::string& package);

// Whether the environment says this is a CI run (CI set to "true" or "1", as GitHub Actions, GitLab CI
// and most other CI services set it). Under CI, a test that cannot run fails instead of skipping, and
// golden images are never rewritten (golden.h).
bool underCi();

// A fresh, empty folder under outputDir() for one test (removed and re-created on each call).
std::filesystem::path scratchDir(const std::string& name);

// A CSV file with a header row; fields may be double-quoted.
struct Csv {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    int column(const std::string& name) const; // -1 when absent
};
Csv readCsv(const std::filesystem::path& path);

// Writes text to a file (for building malformed inputs in tests); readText reads a whole file ("" when
// it cannot be read).
void writeText(const std::filesystem::path& path, const std::string& text);
std::string readText(const std::filesystem::path& path);
void writeBytes(const std::filesystem::path& path, const std::vector<unsigned char>& bytes);

// Wall-clock seconds that f() takes (the readers' "fails fast" checks).
template <typename F> double secondsOf(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Runs a shell command; returns its exit code and puts stdout+stderr into `output`.
int runCommand(const std::string& command, std::string* output = nullptr);

} // namespace vitrine::test
