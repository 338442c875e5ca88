// `vitrine reconstruct PHOTOS... --out DIR`: photographs -> COLMAP structure from motion -> our PatchMatch
// depth maps -> COLMAP fusion and Poisson meshing -> DIR/scan.ply (pipeline/reconstruct/, docs/reconstruct.md).
// Built in a hidden staging folder beside DIR and swapped into place when complete (package/output_folder.h).
#include "args.h"
#include "command.h"
#include "reconstruct_args.h"

#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/pipeline/reconstruct/run.h"

#include <cstdio>

namespace vitrine::app {
namespace {

namespace fs = std::filesystem;
namespace rc = pipeline::reconstruct;

const std::string kUsage = std::string(R"(usage: vitrine reconstruct PHOTOS... --out DIR [options]

Turns photographs of one object (one camera, one size; 20 or more, all around it) into a surface:
COLMAP (Debian package colmap) for the cameras (SIFT features on the CPU, matching, incremental mapping,
undistortion), Vitrine's own multi-view PatchMatch stereo for a depth and normal map per photo, then
COLMAP's depth-map fusion and screened Poisson meshing. Writes
  DIR/scan.ply       the surface in mm (in the marker frame, below), vertex colours
  DIR/fused.ply      the fused dense points with normals
  DIR/sparse/        the cameras and sparse points in COLMAP's text format
  DIR/images/        the undistorted photos (pinhole), at most --max-image-size px per side
  DIR/stereo/        depth_maps/*.geometric.bin, normal_maps/*.geometric.bin, fusion.cfg
  DIR/colmap/        COLMAP's database, its models and colmap.log
  DIR/report.json    photos registered/given, mean reprojection error (px), sparse points, mean track
                     length, depth-map coverage per photo, fused points, mesh faces, seconds per stage

  --out DIR                      a new or empty folder, or an earlier output of reconstruct (replaced only
                                 when the new one is complete); never a folder holding the photos
  --sparse-only                  stop after the cameras and the undistortion (no depth maps, no scan)
)") +
    std::string(reconstructOptionsHelp()) + R"(
Scale and orientation: the markers are found in every undistorted photo, their corners triangulated with
the cameras, and the scale (mm) comes from their known side or from --scale. The scan, fused.ply and
sparse/ are then in the marker frame: mm, +Y the turntable's normal (up), the origin on the turntable under
the object. Without markers the scan keeps the structure from motion's arbitrary unit, and exits 1.

Exit codes: 0 written, in mm; 1 written, but without a scale in mm (no markers found, or --scale could not
be used); 2 bad input or usage (bad option values, too few photos, unreadable or mismatched photos, photos
that do not register, COLMAP missing or failing, no depth found), nothing written.
)";

int run(std::span<const std::string> args) {
    std::vector<OptionSpec> spec = reconstructOptions();
    spec.push_back({"--out"});
    spec.push_back({"--sparse-only", false});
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
    rc::RunSettings s;
    if (auto r = parseReconstructOptions(a, s); !r) return fail(r.message());
    s.sparseOnly = a.has("--sparse-only");

    std::vector<fs::path> photos(a.positional.begin(), a.positional.end());
    auto folder = pipeline::package::OutputFolder::open(*outArg, pipeline::package::OutputMode::Replace, photos, {}, "vitrine reconstruct");
    if (!folder) return fail(folder.message());
    auto r = rc::runReconstruction(photos, folder->dir(), s, pipeline::stderrProgress());
    if (!r) return fail(r.message());
    if (auto p = folder->publish(); !p) return fail(p.message());
    for (const auto& line : r->lines) std::printf("%s\n", line.c_str());
    const std::string out = folder->out().string();
    const int exitCode = r->scaled ? kExitOk : kExitCheckFailed;
    if (s.sparseOnly) {
        std::printf("%s: sparse model (text) and undistorted images%s\n", out.c_str(), r->note.empty() ? ", in mm" : "");
        if (!r->note.empty()) std::printf("%s\n", r->note.c_str());
        return exitCode;
    }
    if (r->markers) std::printf("%s/scan.ply: in mm, in the marker frame (+Y up, origin on the turntable under the object)\n", out.c_str());
    if (!r->note.empty()) std::printf("%s/scan.ply: %s\n", out.c_str(), r->note.c_str());
    return exitCode;
}

const Registrar kRegistrar{{"reconstruct", "photographs -> COLMAP poses -> multi-view stereo -> a scan in mm (scan.ply, sparse model, workspace)", kUsage, run}};

} // namespace
} // namespace vitrine::app
