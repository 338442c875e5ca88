#include "vitrine/pipeline/package/output_folder.h"

#include "vitrine/atomic_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <optional>
#include <sys/file.h>
#include <unistd.h>

#ifndef VITRINE_VERSION
#define VITRINE_VERSION "unknown"
#endif

namespace vitrine::pipeline::package {
namespace fs = std::filesystem;
namespace {

// The manifest's first line. A staging folder's says "staging": it owns everything in it, since only a
// run of ours creates one, under a hidden name; publish() replaces it with the list of files.
constexpr std::string_view kHeader = "vitrine-package 1";
constexpr std::string_view kStagingWord = " staging";

struct Manifest {
    bool staging = false;
    std::vector<std::string> entries; // "a/b.glb" (a file) or "a/" (a folder and all below it)
};

std::optional<Manifest> readManifest(const fs::path& dir) {
    std::ifstream f(dir / kManifestName);
    if (!f) return std::nullopt;
    std::string line;
    if (!std::getline(f, line) || line.rfind(kHeader, 0) != 0) return std::nullopt;
    Manifest m;
    m.staging = line.compare(kHeader.size(), kStagingWord.size(), kStagingWord) == 0;
    while (std::getline(f, line))
        if (!line.empty()) m.entries.push_back(line);
    return m;
}

Result<void> writeManifest(const fs::path& dir, const Manifest& m) {
    std::string text(kHeader);
    if (m.staging) text += kStagingWord;
    text.append(" (vitrine ").append(VITRINE_VERSION).append(")\n");
    for (const auto& e : m.entries) text.append(e).append("\n");
    return writeFileAtomically(dir / kManifestName, std::string_view(text));
}

bool owns(const Manifest& m, const std::string& rel) {
    if (m.staging) return true;
    for (const auto& e : m.entries) {
        if (e == rel) return true;
        if (!e.empty() && e.back() == '/' && rel.compare(0, e.size(), e) == 0) return true;
    }
    return false;
}

// Our own atomic writes' temporary names (vitrine/atomic_file.h: ".NAME.tmp-PID.ext"), left by a killed run.
bool isOurTemporary(const fs::path& name) {
    const std::string s = name.filename().string();
    return s.size() > 1 && s[0] == '.' && s.find(".tmp-") != std::string::npos;
}

// Every non-folder below `dir` (relative, '/'-separated), the manifest and our temporaries left out.
std::vector<std::string> filesBelow(const fs::path& dir) {
    std::vector<std::string> files;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (it->is_directory(ec) && !it->is_symlink(ec)) continue;
        // Lexically: fs::relative resolves symbolic links, which named a link (the reconstruction's links to
        // the photos) by its target's path, so the manifest missed the link and refused the next run.
        const fs::path rel = it->path().lexically_relative(dir);
        if (rel == kManifestName || isOurTemporary(rel)) continue;
        files.push_back(rel.generic_string());
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

std::string describe(const FolderInspection& f) {
    std::string s = f.hasManifest ? "its manifest does not list " : "it has no " + std::string(kManifestName) + " manifest";
    if (!f.hasManifest && !f.foreign.empty()) s += " and holds ";
    for (size_t i = 0; i < f.foreign.size(); ++i) s.append(i ? ", " : "").append(f.foreign[i]);
    if (f.foreign.size() == 3) s += ", ...";
    return s;
}

} // namespace

fs::path resolvedPath(const fs::path& p) {
    std::error_code ec;
    fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
    if (ec) r = fs::absolute(p, ec).lexically_normal();
    // "a/b/" and "a/b" name the same folder.
    if (r.has_relative_path() && r.filename().empty()) r = r.parent_path();
    return r;
}

bool isWithin(const fs::path& inner, const fs::path& outer) {
    auto i = inner.begin();
    for (auto o = outer.begin(); o != outer.end(); ++o, ++i)
        if (i == inner.end() || *i != *o) return false;
    return true;
}

Result<void> checkOutputFile(const fs::path& out, std::span<const fs::path> inputs, std::string_view command) {
    const std::string who = std::string(command) + " --out " + quoted(out) + ": ";
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(out, ec);
    if (fs::is_directory(st)) return makeError(who + "is a folder; give a file name; nothing was written");
    if (fs::is_symlink(st)) return makeError(who + "is a symbolic link: give the file itself; nothing was written");
    const fs::path o = resolvedPath(out);
    for (const fs::path& in : inputs)
        if (resolvedPath(in) == o) return makeError(who + "is the input itself: writing it would destroy it; nothing was written");
    return {};
}

FolderInspection inspectFolder(const fs::path& dir) {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(dir, ec);
    if (!fs::exists(st)) return {FolderState::Absent, {}};
    if (fs::is_symlink(st) || !fs::is_directory(st)) return {FolderState::NotAFolder, {}};
    if (fs::directory_iterator(dir, ec) == fs::directory_iterator()) return {ec ? FolderState::Foreign : FolderState::Empty, {}};
    FolderInspection r{FolderState::Ours, {}};
    const std::optional<Manifest> m = readManifest(dir);
    r.hasManifest = m.has_value();
    for (const std::string& f : filesBelow(dir)) {
        if (m && owns(*m, f)) continue;
        r.state = FolderState::Foreign;
        if (r.foreign.size() < 3) r.foreign.push_back(f);
    }
    if (!m) r.state = FolderState::Foreign; // a folder of empty folders without our manifest is not ours either
    return r;
}

Result<OutputFolder> OutputFolder::open(const fs::path& outArg, OutputMode mode, std::span<const fs::path> inputs,
                                        std::span<const std::string> owned, std::string_view command) {
    const std::string who = std::string(command) + " --out " + quoted(outArg) + ": ";
    std::error_code ec;
    // A symbolic link is refused as it stands: replacing it would drop the link, adding would write
    // wherever it points.
    fs::path given = fs::absolute(outArg, ec).lexically_normal();
    if (given.has_relative_path() && given.filename().empty()) given = given.parent_path();
    if (fs::is_symlink(fs::symlink_status(given, ec)))
        return makeError(who + "is a symbolic link: give the folder itself; nothing was written");
    const fs::path out = resolvedPath(outArg);
    if (out.filename().empty() || out == out.root_path()) return makeError(who + "not a folder name");
    for (const fs::path& input : inputs) {
        const fs::path in = resolvedPath(input);
        if (in == out) return makeError(who + "is the input " + quoted(input) + " itself: choose a new folder; nothing was written");
        if (fs::is_directory(in, ec) && isWithin(out, in))
            return makeError(who + "lies inside the input folder " + quoted(input) + ": choose a folder outside it; nothing was written");
        if (mode == OutputMode::Replace && isWithin(in, out))
            return makeError(who + "holds the input " + quoted(input) +
                             ", which replacing the folder would delete: choose a new folder; nothing was written");
    }
    const FolderInspection state = inspectFolder(out);
    switch (state.state) {
    case FolderState::NotAFolder:
        return makeError(who + "exists and is not a folder (a file or a symbolic link): give a new folder's name; nothing was written");
    case FolderState::Foreign:
        return makeError(who + "is a folder that Vitrine did not make, or holds files it did not write (" + describe(state) +
                         "): Vitrine never replaces or adds to such a folder; choose a new or empty folder; nothing was written");
    default: break;
    }

    OutputFolder f;
    f.m_out = out;
    f.m_mode = mode;
    f.m_command = command;
    const fs::path parent = out.parent_path();
    const std::string name = out.filename().string();
    fs::create_directories(parent, ec);
    if (ec) return makeError(who + "cannot create " + quoted(parent) + ": " + ec.message());
    f.m_lockPath = parent / ("." + name + ".lock");
    f.m_lockFd = ::open(f.m_lockPath.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (f.m_lockFd < 0) return makeError(who + "cannot create the lock " + quoted(f.m_lockPath) + ": " + std::strerror(errno));
    if (::flock(f.m_lockFd, LOCK_EX | LOCK_NB) != 0) {
        ::close(f.m_lockFd);
        f.m_lockFd = -1;
        return makeError(who + "another vitrine run is writing this folder (it holds " + quoted(f.m_lockPath) +
                         "): wait for it to finish; nothing was written");
    }

    if (mode == OutputMode::Replace) {
        // Staging and set-aside folders that a killed run of ours left beside OUT (we hold the lock, so no
        // live run owns them): they carry our manifest, so they are ours to remove.
        const std::string partial = "." + name + ".partial-", old = "." + name + ".old-";
        for (const auto& e : fs::directory_iterator(parent, ec)) {
            const std::string n = e.path().filename().string();
            if (n.rfind(partial, 0) != 0 && n.rfind(old, 0) != 0) continue;
            const FolderState s = inspectFolder(e.path()).state;
            if (s == FolderState::Ours || s == FolderState::Empty) fs::remove_all(e.path(), ec);
        }
        f.m_dir = parent / (partial + std::to_string(::getpid()));
        fs::create_directory(f.m_dir, ec);
        if (ec) return makeError(who + "cannot create the staging folder " + quoted(f.m_dir) + ": " + ec.message());
        if (auto w = writeManifest(f.m_dir, {true, {}}); !w) return w.error();
    } else {
        f.m_dir = out;
        fs::create_directories(out, ec);
        if (ec) return makeError(who + "cannot create the folder: " + ec.message());
        // The entries are recorded before anything is written, so that a killed run leaves only files the
        // manifest owns, and the next run may overwrite them.
        Manifest m = readManifest(out).value_or(Manifest{});
        for (const std::string& o : owned)
            if (std::find(m.entries.begin(), m.entries.end(), o) == m.entries.end()) m.entries.push_back(o);
        f.m_manifest = m.entries;
        if (auto w = writeManifest(out, m); !w) return w.error();
    }
    return f;
}

OutputFolder::OutputFolder(OutputFolder&& o) noexcept
    : m_out(std::move(o.m_out)), m_dir(std::move(o.m_dir)), m_mode(o.m_mode), m_manifest(std::move(o.m_manifest)),
      m_command(std::move(o.m_command)), m_lockFd(o.m_lockFd), m_lockPath(std::move(o.m_lockPath)), m_published(o.m_published) {
    o.m_lockFd = -1;
    o.m_published = true; // the moved-from object owns nothing
    o.m_dir.clear();
}

OutputFolder::~OutputFolder() {
    std::error_code ec;
    if (!m_published && m_mode == OutputMode::Replace && !m_dir.empty()) fs::remove_all(m_dir, ec);
    release();
}

void OutputFolder::release() {
    if (m_lockFd < 0) return;
    // Unlinked while still held: a run that opens the name now gets a new file and its own lock, which
    // is right, since this run has finished with the folder.
    std::error_code ec;
    fs::remove(m_lockPath, ec);
    ::close(m_lockFd);
    m_lockFd = -1;
}

Result<void> OutputFolder::publish() {
    const std::string who = m_command + " --out " + quoted(m_out) + ": ";
    if (m_mode == OutputMode::Add) {
        m_published = true;
        release();
        return {};
    }
    if (auto w = writeManifest(m_dir, {false, filesBelow(m_dir)}); !w) return w.error();
    const FolderState now = inspectFolder(m_out).state;
    if (now == FolderState::Foreign || now == FolderState::NotAFolder) {
        m_published = true; // keep the work: the staging folder stays, and the message says where
        release();
        return makeError(who + "changed during the run and is no longer Vitrine's to replace; the new package is in " + quoted(m_dir));
    }
    if (now == FolderState::Absent) {
        if (::renameat2(AT_FDCWD, m_dir.c_str(), AT_FDCWD, m_out.c_str(), RENAME_NOREPLACE) != 0 &&
            (errno != EINVAL || ::rename(m_dir.c_str(), m_out.c_str()) != 0))
            return makeError(who + "cannot move the new package into place: " + std::strerror(errno));
    } else if (::renameat2(AT_FDCWD, m_dir.c_str(), AT_FDCWD, m_out.c_str(), RENAME_EXCHANGE) == 0) {
        // One atomic step: OUT is the new package, and the staging name now holds the earlier one.
        std::error_code ec;
        fs::remove_all(m_dir, ec);
    } else {
        if (errno != EINVAL) return makeError(who + "cannot swap the new package into place: " + std::strerror(errno));
        // A filesystem without RENAME_EXCHANGE: two renames, the earlier package set aside under a hidden
        // name that the next run cleans up if this one is killed in between.
        const fs::path aside = m_out.parent_path() / ("." + m_out.filename().string() + ".old-" + std::to_string(::getpid()));
        if (::rename(m_out.c_str(), aside.c_str()) != 0) return makeError(who + "cannot move the earlier package aside: " + std::strerror(errno));
        if (::rename(m_dir.c_str(), m_out.c_str()) != 0) {
            const int e = errno;
            (void)::rename(aside.c_str(), m_out.c_str());
            return makeError(who + "cannot move the new package into place: " + std::strerror(e));
        }
        std::error_code ec;
        fs::remove_all(aside, ec);
    }
    m_published = true;
    release();
    return {};
}

} // namespace vitrine::pipeline::package
