// `vitrine reconstruct PHOTOS... --out DIR`: photographs -> COLMAP structure from motion -> a dense
// workspace (pipeline/reconstruct/reconstruct.h, docs/reconstruct.md). Built in a hidden staging folder
// beside DIR and renamed into place when complete, so a failed or killed run leaves nothing under DIR.
#include "args.h"
#include "command.h"

#include "vitrine/atomic_file.h"
#include "vitrine/pipeline/reconstruct/reconstruct.h"

#include <cstdio>
#include <unistd.h>

namespace vitrine::app {
namespace {

namespace fs = std::filesystem;
namespace rc = pipeline::reconstruct;

constexpr std::string_view kUsage = R"(usage: vitrine reconstruct PHOTOS... --out DIR [options]

Turns photographs of one object (one camera, one size; 20 or more, all around it) into a sparse model
and a dense workspace with COLMAP (Debian package colmap): SIFT features on the CPU, matching, incremental
mapping, undistortion. Writes
  DIR/sparse/        the model in COLMAP's text format (cameras.txt, images.txt, points3D.txt)
  DIR/images/        the undistorted photos (pinhole), at most --max-image-size px per side
  DIR/stereo/        the dense workspace's map folders, fusion.cfg and patch-match.cfg
  DIR/colmap/        COLMAP's database, its models and colmap.log
  DIR/report.json    photos registered/given, mean reprojection error (px), sparse points, mean track
                     length, seconds per stage
The depth maps (multi-view stereo) are not part of this build yet: reconstruct stops after the sparse
model and the undistortion, and says so.

  --out DIR                      the output folder; must not exist or be empty
  --max-image-size N             side of the undistorted images, px (default 2000)
  --max-features N               SIFT features per photo (default 4000; matching time grows with its square)
  --threads N                    COLMAP's worker threads (default -1: all cores)
  --matcher exhaustive|sequential  every pair of photos (default), or each with the next 10 in name
                                 order (photos taken in order around a turntable; much faster for many)
  --min-registered F             fail when fewer than this fraction of the photos register (default 0.75)
  --colmap PATH                  the COLMAP executable (default: colmap on PATH)

Exit codes: 0 written; 2 bad input or usage (too few photos, unreadable or mismatched photos, photos that
do not register, COLMAP missing or failing), nothing written.
)";

// Refuses an --out that exists and is not empty; the staging folder is a hidden sibling
// ".NAME.partial-PID". (Kept private and minimal, to be replaced by the shared output-folder helper.)
struct Staging {
    fs::path dir;
    bool keep = false;
    ~Staging() {
        std::error_code ec;
        if (!keep && !dir.empty()) fs::remove_all(dir, ec);
    }
};

Result<fs::path> stagingFor(const fs::path& out) {
    std::error_code ec;
    if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
        return makeError(out.string() + ": exists and is not an empty folder; choose another --out or remove it");
    fs::create_directories(out.parent_path(), ec);
    if (ec) return makeError(out.parent_path().string() + ": cannot create the folder: " + ec.message());
    std::string name(".");
    name.append(out.filename().string()).append(".partial-").append(std::to_string(::getpid()));
    const fs::path staging = out.parent_path() / name;
    fs::remove_all(staging, ec);
    return staging;
}

int run(std::span<const std::string> args) {
    const std::vector<OptionSpec> spec{{"--out"}, {"--max-image-size"}, {"--max-features"}, {"--threads"}, {"--matcher"}, {"--min-registered"}, {"--colmap"}};
    auto fail = [](const std::string& m) {
        std::fprintf(stderr, "vitrine reconstruct: %s\n", m.c_str());
        return kExitUsage;
    };
    auto parsed = parseArgs(args, spec);
    if (!parsed) return fail(parsed.message() + " (see vitrine reconstruct --help)");
    const ParsedArgs& a = *parsed;
    if (a.positional.empty()) return fail("expected the PHOTOS (see vitrine reconstruct --help)");
    auto outArg = a.get("--out");
    if (!outArg) return fail("--out DIR is required");
    rc::ReconstructSettings s;
    auto intOption = [&](const char* name, int lo, int hi, int* dst) -> Result<void> {
        if (auto v = a.get(name)) {
            auto n = parseInt(*v, name);
            if (!n) return n.error();
            if (*n < lo || *n > hi) return makeError(std::string(name) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
            *dst = *n;
        }
        return {};
    };
    if (auto r = intOption("--max-image-size", 256, 16384, &s.maxImageSize); !r) return fail(r.message());
    if (auto r = intOption("--max-features", 500, 100000, &s.maxFeatures); !r) return fail(r.message());
    if (auto r = intOption("--threads", -1, 1024, &s.colmap.threads); !r) return fail(r.message());
    if (s.colmap.threads == 0) return fail("--threads must be -1 (all cores) or at least 1");
    if (auto v = a.get("--matcher")) {
        if (*v == "exhaustive") s.matcher = rc::Matcher::Exhaustive;
        else if (*v == "sequential") s.matcher = rc::Matcher::Sequential;
        else return fail("--matcher must be exhaustive or sequential");
    }
    if (auto v = a.get("--min-registered")) {
        auto x = parseNumber(*v, "--min-registered");
        if (!x) return fail(x.message());
        if (!(*x >= 0 && *x <= 1)) return fail("--min-registered must be in [0, 1]");
        s.minRegisteredFraction = *x;
    }
    if (auto v = a.get("--colmap")) s.colmap.binary = *v;

    const fs::path out = fs::absolute(*outArg).lexically_normal();
    if (out.filename().empty()) return fail("--out: not a folder name: " + out.string());
    auto stagingDir = stagingFor(out);
    if (!stagingDir) return fail(stagingDir.message());
    Staging staging{*stagingDir};
    std::vector<fs::path> photos(a.positional.begin(), a.positional.end());
    auto r = rc::reconstructSparse(photos, staging.dir, s, pipeline::stderrProgress());
    if (!r) return fail(r.message());
    const std::string note = "depth maps not computed: the multi-view stereo stage is not part of this build yet; the workspace holds the sparse "
                             "model and the undistorted images";
    if (auto w = writeFileAtomically(staging.dir / "report.json", std::string_view(rc::reconstructReportJson(*r, s, note))); !w) return fail(w.message());
    std::error_code ec;
    if (fs::exists(out, ec)) fs::remove(out, ec); // an empty folder (checked above)
    fs::rename(staging.dir, out, ec);
    if (ec) return fail(out.string() + ": cannot move the result into place: " + ec.message());
    staging.keep = true;
    double total = 0;
    for (const auto& st : r->stages) total += st.seconds;
    std::printf("%zu of %zu photos registered, %zu sparse points, mean reprojection error %.3f px, mean track length %.2f, %.1f s\n", r->photosRegistered,
                r->photosGiven, r->model.points.size(), r->model.meanReprojectionError(), r->model.meanTrackLength(), total);
    std::printf("%s: sparse model (text) and undistorted images; %s\n", out.string().c_str(), note.c_str());
    return kExitOk;
}

const Registrar kRegistrar{{"reconstruct", "photographs -> COLMAP structure from motion -> sparse model and dense workspace", kUsage, run}};

} // namespace
} // namespace vitrine::app
