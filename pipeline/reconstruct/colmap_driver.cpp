// COLMAP as a subprocess (pipeline/include/vitrine/pipeline/reconstruct/colmap_driver.h): fork and execve
// (no shell). A failed exec is reported back through a close-on-exec pipe (Stevens & Rago, "Advanced
// Programming in the UNIX Environment", §8), so "not installed" is told apart from "ran and failed".
#include "vitrine/pipeline/reconstruct/colmap_driver.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <thread>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace vitrine::pipeline::reconstruct {
namespace {

using Clock = std::chrono::steady_clock;

std::string secondsText(double s) {
    char b[32];
    std::snprintf(b, sizeof b, "%.0f", s);
    return b;
}

// This process's environment with `extra` ("NAME=value") replacing or adding entries.
std::vector<std::string> environmentWith(const std::vector<std::string>& extra) {
    std::map<std::string, std::string> env;
    for (char** e = environ; e && *e; ++e) {
        const std::string entry(*e);
        const size_t eq = entry.find('=');
        if (eq != std::string::npos) env[entry.substr(0, eq)] = entry;
    }
    for (const auto& entry : extra) {
        const size_t eq = entry.find('=');
        if (eq != std::string::npos) env[entry.substr(0, eq)] = entry;
    }
    std::vector<std::string> out;
    for (auto& [name, entry] : env) out.push_back(entry);
    return out;
}

std::vector<char*> cArray(std::vector<std::string>& strings) {
    std::vector<char*> out;
    for (auto& s : strings) out.push_back(s.data());
    out.push_back(nullptr);
    return out;
}

// Waits for `pid` until `deadline`; true with its status when it ended.
bool waitUntil(pid_t pid, Clock::time_point deadline, int* status) {
    auto nap = std::chrono::milliseconds(2);
    for (;;) {
        const pid_t r = ::waitpid(pid, status, WNOHANG);
        if (r == pid) return true;
        if (r < 0 && errno != EINTR) { // nothing to wait for (should not happen): report it as ended
            *status = 0;
            return true;
        }
        if (Clock::now() >= deadline) return false;
        std::this_thread::sleep_for(nap);
        nap = std::min(nap * 2, std::chrono::milliseconds(50));
    }
}

// The first executable `name` in a folder of $PATH; "" when there is none.
std::string findOnPath(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
    size_t start = 0;
    while (start <= dirs.size()) {
        const size_t end = std::min(dirs.find(':', start), dirs.size());
        const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
        const std::string candidate = dir + "/" + name;
        if (::access(candidate.c_str(), X_OK) == 0) return candidate;
        start = end + 1;
    }
    return "";
}

bool isErrorLine(const std::string& line) {
    // glog's error and fatal lines start with E or F and the date (E1222 ...); COLMAP's option parser and
    // its own checks print "ERROR: ..." and "Check failed: ...".
    const bool glog = line.size() > 5 && (line[0] == 'E' || line[0] == 'F') && std::isdigit(static_cast<unsigned char>(line[1])) &&
                      std::isdigit(static_cast<unsigned char>(line[4]));
    return glog || line.find("ERROR") != std::string::npos || line.find("Check failed") != std::string::npos ||
           line.find("error:") != std::string::npos || line.find("Error:") != std::string::npos ||
           line.find("failed") != std::string::npos;
}

std::string logErrorLine(const std::filesystem::path& logFile, std::uintmax_t fromOffset) {
    std::ifstream in(logFile, std::ios::binary);
    if (!in) return "";
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(logFile, ec);
    if (ec) return "";
    constexpr std::uintmax_t kTail = 64 * 1024; // the end of a long run's log says why it stopped
    const std::uintmax_t start = std::max(fromOffset, size > kTail ? size - kTail : 0);
    in.seekg(std::streamoff(start));
    std::string line, lastError, lastLine;
    while (std::getline(in, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        // Qt and progress output may carry carriage returns mid-line; keep the last segment.
        if (const size_t cr = line.rfind('\r'); cr != std::string::npos) line = line.substr(cr + 1);
        if (line.empty()) continue;
        lastLine = line;
        if (isErrorLine(line)) lastError = line;
    }
    std::string out = lastError.empty() ? lastLine : lastError;
    // Drop glog's "E1222 01:02:03.456789 12345 file.cc:12] " prefix.
    if (const size_t b = out.find("] "); b != std::string::npos && b < 60 && !out.empty() && (out[0] == 'E' || out[0] == 'F' || out[0] == 'W' || out[0] == 'I'))
        out = out.substr(b + 2);
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 0x20) c = ' ';
    if (out.size() > 200) out = out.substr(0, 197) + "...";
    return out;
}

} // namespace

Result<ProcessRun> runProcess(const std::vector<std::string>& argv, const std::vector<std::string>& extraEnv,
                              const std::filesystem::path& logFile, double timeoutSeconds) {
    if (argv.empty() || argv[0].empty()) return makeError("runProcess: no program given");
    if (!(timeoutSeconds > 0)) return makeError("runProcess: the time limit must be positive");
    const bool search = argv[0].find('/') == std::string::npos;
    const std::string program = search ? findOnPath(argv[0]) : argv[0];
    if (program.empty() || ::access(program.c_str(), F_OK) != 0) return makeError(argv[0] + ": no such program" + (search ? " on PATH" : ""));
    const int logFd = ::open(logFile.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (logFd < 0) return makeError(logFile.string() + ": cannot open the log: " + std::strerror(errno));
    const int nullFd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    int errPipe[2];
    if (nullFd < 0 || ::pipe2(errPipe, O_CLOEXEC) != 0) {
        ::close(logFd);
        if (nullFd >= 0) ::close(nullFd);
        return makeError("runProcess: cannot set up the child's files: " + std::string(std::strerror(errno)));
    }
    std::vector<std::string> args = argv, env = environmentWith(extraEnv);
    std::vector<char*> cargs = cArray(args), cenv = cArray(env);
    const pid_t parent = ::getpid();
    const auto t0 = Clock::now();
    const pid_t pid = ::fork();
    if (pid == 0) {
        // The child: only async-signal-safe calls until exec. Its own process group (a time-out kills
        // COLMAP and anything it started); killed when this process dies, even by SIGKILL, so that an
        // interrupted `vitrine reconstruct` leaves no COLMAP running (prctl(2), PR_SET_PDEATHSIG);
        // default signal dispositions and an empty mask, whatever the parent had.
        ::setpgid(0, 0);
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() != parent) ::_exit(127);
        sigset_t none;
        sigemptyset(&none);
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        for (int sig = 1; sig < NSIG; ++sig) ::signal(sig, SIG_DFL);
        ::dup2(nullFd, 0);
        ::dup2(logFd, 1);
        ::dup2(logFd, 2);
        ::execve(program.c_str(), cargs.data(), cenv.data());
        const int e = errno;
        [[maybe_unused]] const ssize_t w = ::write(errPipe[1], &e, sizeof e);
        ::_exit(127);
    }
    const int forkErrno = errno;
    ::close(errPipe[1]);
    ::close(logFd);
    ::close(nullFd);
    if (pid < 0) {
        ::close(errPipe[0]);
        return makeError(argv[0] + ": cannot start it: " + std::strerror(forkErrno));
    }
    ::setpgid(pid, pid); // also here, so that a kill of the group right away cannot miss it
    int execErrno = 0;
    ssize_t n;
    while ((n = ::read(errPipe[0], &execErrno, sizeof execErrno)) < 0 && errno == EINTR) {
    }
    ::close(errPipe[0]);
    if (n == ssize_t(sizeof execErrno)) { // exec failed: the pipe carried its errno
        int status;
        while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        if (execErrno == ENOENT) return makeError(argv[0] + ": no such program" + (search ? " on PATH" : ""));
        return makeError(argv[0] + ": cannot start it: " + std::strerror(execErrno));
    }

    const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeoutSeconds));
    int status = 0;
    if (!waitUntil(pid, deadline, &status)) {
        ::kill(-pid, SIGTERM);
        if (!waitUntil(pid, Clock::now() + std::chrono::seconds(2), &status)) {
            ::kill(-pid, SIGKILL);
            while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
        }
        ::kill(-pid, SIGKILL); // whatever the program left running in its group
        return makeError(argv[0] + " timed out after " + secondsText(timeoutSeconds) + " s");
    }
    ProcessRun run;
    run.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (WIFSIGNALED(status))
        return makeError(argv[0] + " was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")");
    run.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return run;
}

std::string lastErrorLine(const std::filesystem::path& logFile) { return logErrorLine(logFile, 0); }

Result<ProcessRun> runColmap(const ColmapSettings& settings, const std::string& subcommand, const std::vector<std::string>& args,
                             const std::filesystem::path& logFile, double timeoutSeconds) {
    std::vector<std::string> argv{settings.binary, subcommand};
    argv.insert(argv.end(), args.begin(), args.end());
    std::error_code ec;
    const std::uintmax_t before = std::filesystem::exists(logFile, ec) ? std::filesystem::file_size(logFile, ec) : 0;
    {
        // A header per run, so that the log says which command wrote what follows.
        std::ofstream log(logFile, std::ios::app);
        log << "\n==== colmap";
        for (size_t i = 1; i < argv.size(); ++i) log << ' ' << argv[i];
        log << "\n";
    }
    const std::string what = "colmap " + subcommand;
    const std::string logNote = " (log: " + logFile.string() + ")";
    auto run = runProcess(argv, {"QT_QPA_PLATFORM=offscreen"}, logFile, timeoutSeconds);
    if (!run) {
        const std::string& m = run.message();
        if (m.find("no such program") != std::string::npos)
            return makeError(settings.binary == "colmap" ? std::string("colmap is not installed: apt-get install colmap")
                                                         : settings.binary + ": no such program (the COLMAP executable); apt-get install colmap");
        if (m.find("timed out") != std::string::npos) return makeError(what + " timed out after " + secondsText(timeoutSeconds) + " s" + logNote);
        if (m.find("killed by signal") != std::string::npos) {
            const std::string why = logErrorLine(logFile, before);
            return makeError(what + " crashed: " + m.substr(m.find("killed")) + (why.empty() ? "" : ": " + why) + logNote);
        }
        return makeError(what + ": " + m);
    }
    if (run->exitCode != 0) {
        const std::string why = logErrorLine(logFile, before);
        return makeError(what + " failed (exit " + std::to_string(run->exitCode) + ")" + (why.empty() ? "" : ": " + why) + logNote);
    }
    return run;
}

} // namespace vitrine::pipeline::reconstruct
