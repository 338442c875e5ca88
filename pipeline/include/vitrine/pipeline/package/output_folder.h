#pragma once
// Output folders that never destroy what Vitrine did not make (docs/architecture.md, "Outputs").
//
// Every folder a subcommand writes carries a manifest, OUT/.vitrine-package: its first line names the
// format and the Vitrine version, each further line a file the program wrote ("derived/mid.glb") or a
// folder all of whose contents it owns ("textures/"). A folder is *ours* when it has that manifest and
// every file in it is listed there (hidden temporary names of our own atomic writes excepted). Only an
// absent folder, an empty one or one of ours may be replaced or added to; anything else is refused up
// front with the reason, before any work starts, and nothing is written:
//   - a file (or a symbolic link) where the folder should be;
//   - a non-empty folder without the manifest, or with files the manifest does not list (a user's notes);
//   - for a replaced folder, one that holds an input of the run (the input's own folder included), or one
//     inside an input folder.
// A lock (flock on the hidden sibling .NAME.lock, released by the kernel even on SIGKILL) makes a second
// concurrent run into the same folder refuse.
#include "vitrine/result.h"

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace vitrine::pipeline::package {

inline constexpr std::string_view kManifestName = ".vitrine-package";

// What is at a would-be output path.
enum class FolderState { Absent, Empty, Ours, Foreign, NotAFolder };

struct FolderInspection {
    FolderState state = FolderState::Absent;
    std::vector<std::string> foreign; // for Foreign: up to a few paths (relative) the manifest does not own
    bool hasManifest = false;
};
FolderInspection inspectFolder(const std::filesystem::path& dir);

// How a command uses its --out folder.
enum class OutputMode {
    Replace, // the command writes a whole new folder (process, master, reconstruct): built in a hidden
             // staging sibling and swapped into place when complete, so a killed run leaves the earlier one
    Add,     // the command adds files to a folder (derive, bake into a package; color apply, denoise):
             // written in place, each file atomically, under names it declares up front
};

// An output folder being written. Move-only; the destructor removes an unpublished staging folder and
// releases the lock.
class OutputFolder {
public:
    // Checks `out` against the rules above and against `inputs` (files or folders read by the run), takes
    // the lock, and prepares the folder. For Add, `owned` lists what the command will write, relative to
    // `out`: file paths, or folder paths ending in '/' whose whole contents it may replace. (An input inside
    // a folder of ours is ours too, so Add may overwrite it: `bake` replaces derived/low.glb by its textured
    // version.) `command` names the subcommand in messages.
    static Result<OutputFolder> open(const std::filesystem::path& out, OutputMode mode, std::span<const std::filesystem::path> inputs,
                                     std::span<const std::string> owned, std::string_view command);

    OutputFolder(OutputFolder&&) noexcept;
    OutputFolder& operator=(OutputFolder&&) = delete;
    OutputFolder(const OutputFolder&) = delete;
    ~OutputFolder();

    // Where to write: the staging folder (Replace) or the folder itself (Add).
    const std::filesystem::path& dir() const { return m_dir; }
    // The final folder.
    const std::filesystem::path& out() const { return m_out; }

    // Replace: records every file in the manifest and swaps the staging folder into place atomically
    // (renameat2 RENAME_EXCHANGE), then removes the earlier folder, which the rules above made ours or
    // empty; it is re-checked first, so a folder that changed during the run is refused, not replaced.
    // Add: records the files written in the manifest. Either way the lock is released afterwards.
    Result<void> publish();

private:
    OutputFolder() = default;
    void release();

    std::filesystem::path m_out, m_dir;
    OutputMode m_mode = OutputMode::Replace;
    std::vector<std::string> m_manifest; // entries carried over (Add) besides the files found at publish
    std::string m_command;
    int m_lockFd = -1;
    std::filesystem::path m_lockPath;
    bool m_published = false;
};

// For a command that writes one named file (`render --out FILE.png`, `color calibrate --out P.json`):
// refuses, before any work, a path that is a folder or a symbolic link, or that names one of `inputs`.
// (An existing file the user names is replaced, atomically, as with any tool's -o.)
Result<void> checkOutputFile(const std::filesystem::path& out, std::span<const std::filesystem::path> inputs, std::string_view command);

// Paths equal after making them absolute, normal and resolving symbolic links of the existing part.
std::filesystem::path resolvedPath(const std::filesystem::path& p);
// True when `inner` is `outer` or lies below it (both resolved).
bool isWithin(const std::filesystem::path& inner, const std::filesystem::path& outer);

} // namespace vitrine::pipeline::package
