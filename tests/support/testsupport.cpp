#include "testsupport.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>

namespace vitrine::test {
namespace fs = std::filesystem;

// The environment overrides the paths compiled in by tests/support/CMakeLists.txt.
static fs::path envPath(const char* name, const char* compiled) {
    const char* v = std::getenv(name);
    return fs::path(v && *v ? v : compiled);
}

fs::path sourceDir() { return envPath("VITRINE_SOURCE_DIR", VITRINE_TEST_SOURCE_DIR); }
fs::path sharedDataDir() { return VITRINE_TEST_COLOUR_DATA; }
fs::path outputDir() {
    fs::path p = envPath("VITRINE_TEST_OUTPUT", VITRINE_TEST_OUTPUT_DIR);
    fs::create_directories(p);
    return p;
}
fs::path vitrineBinary() { return envPath("VITRINE_BIN", VITRINE_TEST_BIN); }

fs::path scratchDir(const std::string& name) {
    fs::path p = outputDir() / "scratch" / name;
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}

::testing::AssertionResult requireFile(const fs::path& path, const std::string& package) {
    std::error_code ec;
    if (fs::is_regular_file(path, ec) && std::ifstream(path, std::ios::binary)) return ::testing::AssertionSuccess();
    const bool npm = path.string().find("node_modules") != std::string::npos;
    return ::testing::AssertionFailure() << "missing test data: " << path.string() << " (from the " << (npm ? "npm" : "Debian")
                                         << " package " << package << ", which scripts/setup.sh installs)";
}

bool underCi() {
    const char* v = std::getenv("CI");
    if (!v) return false;
    const std::string s(v);
    return s == "true" || s == "1" || s == "TRUE" || s == "True" || s == "yes";
}

int Csv::column(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return int(i);
    return -1;
}

static std::vector<std::string> splitCsvLine(const std::string& line) {
    std::vector<std::string> out;
    std::string field;
    bool quoted = false;
    for (char c : line) {
        if (c == '"') quoted = !quoted;
        else if (c == ',' && !quoted) out.push_back(field), field.clear();
        else if (c != '\r') field += c;
    }
    out.push_back(field);
    return out;
}

Csv readCsv(const fs::path& path) {
    std::ifstream f(path);
    if (!f) {
        const bool colour = path.string().rfind(sharedDataDir().string(), 0) == 0;
        throw std::runtime_error("missing test data: cannot open " + path.string() +
                                 (colour ? " (the repository's reference colour data, data/colour/)" : ""));
    }
    Csv csv;
    std::string line;
    if (std::getline(f, line)) csv.header = splitCsvLine(line);
    while (std::getline(f, line))
        if (!line.empty()) csv.rows.push_back(splitCsvLine(line));
    return csv;
}

void writeText(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
}

std::string readText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeBytes(const fs::path& path, const std::vector<unsigned char>& bytes) {
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

int runCommand(const std::string& command, std::string* output) {
    FILE* p = popen((command + " 2>&1").c_str(), "r");
    if (!p) return -1;
    std::string out;
    char buf[4096];
    while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
    int status = pclose(p);
    if (output) *output = out;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace vitrine::test
