// `vitrine reconstruct PHOTOS... --out DIR`: photographs -> COLMAP structure from motion -> our PatchMatch
// depth maps -> COLMAP fusion and Poisson meshing -> DIR/scan.ply (pipeline/reconstruct/, docs/reconstruct.md).
// Built in a hidden staging folder beside DIR and swapped into place when complete (package/output_folder.h).
#include "args.h"
#include "command.h"

#include "vitrine/atomic_file.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/pipeline/reconstruct/dense.h"
#include "vitrine/pipeline/reconstruct/markers.h"
#include "vitrine/pipeline/reconstruct/reconstruct.h"

#include <cstdio>

namespace vitrine::app {
namespace {

namespace fs = std::filesystem;
namespace rc = pipeline::reconstruct;

constexpr std::string_view kUsage = R"(usage: vitrine reconstruct PHOTOS... --out DIR [options]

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
  --max-image-size N             side of the undistorted images and depth maps, px (default 1000: the depth
                                 maps cost about 13 CPU-s per megapixel and source view, docs/mvs.md)
  --sources N                    source views per depth map (default 6)
  --sparse-only                  stop after the cameras and the undistortion (no depth maps, no scan)
  --max-features N               SIFT features per photo (default 4000; matching time grows with its square)
  --threads N                    COLMAP's worker threads (default -1: all cores)
  --matcher exhaustive|sequential  every pair of photos (default), or each with the next 10 in name
                                 order (photos taken in order around a turntable; much faster for many)
  --min-registered F             fail when fewer than this fraction of the photos register (default 0.75)
  --colmap PATH                  the COLMAP executable (default: colmap on PATH)
  --markers aruco:DICT[:SIZE_MM] the printed ArUco markers on the turntable: their dictionary (4X4_50,
                                 5X5_100, 6X6_250, ARUCO_ORIGINAL, ...) and the side of a marker's black
                                 square in mm (default aruco:4X4_50:40, the sheet in assets/markers/)
  --scale A:B=MM                 the measured distance between the centres of markers A and B, in mm; it
                                 sets the scale (the marker size, when given, is then only checked)

Scale and orientation: the markers are found in every undistorted photo, their corners triangulated with
the cameras, and the scale (mm) comes from their known side or from --scale. The scan, fused.ply and
sparse/ are then in the marker frame: mm, +Y the turntable's normal (up), the origin on the turntable under
the object. Without markers the scan keeps the structure from motion's arbitrary unit, and exits 1.

Exit codes: 0 written, in mm; 1 written, but without a scale in mm (no markers found, or --scale could not
be used); 2 bad input or usage (bad option values, too few photos, unreadable or mismatched photos, photos
that do not register, COLMAP missing or failing, no depth found), nothing written.
)";

int run(std::span<const std::string> args) {
    const std::vector<OptionSpec> spec{{"--out"},     {"--max-image-size"}, {"--max-features"}, {"--threads"},           {"--matcher"},
                                       {"--sources"}, {"--min-registered"}, {"--colmap"},       {"--sparse-only", false},
                                       {"--markers"}, {"--scale"}};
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
    s.maxImageSize = 1000;
    rc::DenseSettings ds;
    ds.mvs.maxSourceViews = ds.selection.maxSourceViews = 6;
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
    if (auto r = intOption("--sources", 1, 32, &ds.mvs.maxSourceViews); !r) return fail(r.message());
    ds.selection.maxSourceViews = ds.mvs.maxSourceViews;
    ds.mvs.threads = s.colmap.threads > 0 ? s.colmap.threads : 0;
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
    rc::MarkerSettings ms;
    if (auto v = a.get("--markers")) {
        auto spec = rc::parseMarkerSpec(*v);
        if (!spec) return fail(spec.message());
        ms.spec = *spec;
    }
    if (auto v = a.get("--scale")) {
        auto d = rc::parseKnownDistance(*v);
        if (!d) return fail(d.message());
        ms.distance = *d;
    }
    if (!(ms.spec.sizeMm > 0) && !ms.distance)
        return fail("--markers " + ms.spec.dictionary + " without a size needs --scale A:B=MM (or give the size: aruco:" + ms.spec.dictionary + ":SIZE_MM)");

    std::vector<fs::path> photos(a.positional.begin(), a.positional.end());
    auto folder = pipeline::package::OutputFolder::open(*outArg, pipeline::package::OutputMode::Replace, photos, {}, "vitrine reconstruct");
    if (!folder) return fail(folder.message());
    const fs::path stage = folder->dir();
    auto progress = pipeline::stderrProgress();
    auto r = rc::reconstructSparse(photos, stage, s, progress);
    if (!r) return fail(r.message());
    double total = 0;
    for (const auto& st : r->stages) total += st.seconds;
    std::printf("%zu of %zu photos registered, %zu sparse points, mean reprojection error %.3f px, mean track length %.2f, %.1f s\n", r->photosRegistered,
                r->photosGiven, r->model.points.size(), r->model.meanReprojectionError(), r->model.meanTrackLength(), total);
    // Markers: scale and orientation, applied to the sparse model before the dense stage so that every
    // file of the workspace (sparse/, the depth maps, fused.ply, scan.ply) is in the one marker frame.
    auto markers = rc::scaleFromMarkers(stage, ms, progress);
    std::string note;
    const rc::MarkerResult* mr = nullptr;
    if (markers) {
        rc::transformModel(r->model, markers->toMarkerFrame);
        if (auto w = rc::writeTextModel(stage / "sparse", r->model); !w) return fail(w.message());
        mr = &*markers;
        std::printf("markers: %zu ids in %zu of %zu photos, %zu corners triangulated (%.2f px rms); scale %.6g mm per unit from %s; "
                    "edge residual rms %.3f %% max %.3f %%; plane rms %.3f mm\n",
                    markers->markers.size(), markers->photosWithMarkers, markers->photosSearched, markers->cornersTriangulated,
                    markers->cornerReprojectionRmsPx, markers->scale, markers->scaleSource.c_str(), markers->edgeResidualRmsPercent,
                    markers->edgeResidualMaxPercent, markers->planeRmsMm);
        if (markers->sizeScale && markers->distanceScale)
            std::printf("markers: the marker size gives %.6g mm per unit, --scale %.6g (%+.3f %%); --scale is used\n", *markers->sizeScale,
                        *markers->distanceScale, 100 * (*markers->sizeScale / *markers->distanceScale - 1));
        if (!markers->distanceProblem.empty()) note = markers->distanceProblem + "; the scale is from the marker size";
    } else {
        note = "the scan keeps the structure from motion's arbitrary unit: " + markers.message();
    }
    const bool scaled = markers.ok() && markers->distanceProblem.empty();
    const int exitCode = scaled ? kExitOk : kExitCheckFailed;
    if (a.has("--sparse-only")) {
        const std::string sparseNote = "--sparse-only: no depth maps; the workspace holds the sparse model and the undistorted images" + (note.empty() ? "" : "; " + note);
        if (auto w = writeFileAtomically(stage / "report.json", std::string_view(rc::reconstructReportJson(*r, s, sparseNote, nullptr, nullptr, 0, mr))); !w)
            return fail(w.message());
        if (auto p = folder->publish(); !p) return fail(p.message());
        std::printf("%s: sparse model (text) and undistorted images%s\n", folder->out().string().c_str(), note.empty() ? ", in mm" : "");
        if (!note.empty()) std::printf("%s\n", note.c_str());
        return exitCode;
    }
    auto dense = rc::estimateDense(stage, ds, progress);
    if (!dense) return fail(dense.message());
    rc::FuseSettings fs_;
    fs_.colmap = s.colmap;
    fs_.poissonDepth = 10;
    auto fused = rc::fuseAndMesh(stage, fs_, progress);
    if (!fused) return fail(fused.message());
    std::error_code ec;
    fs::rename(fused->meshPly, stage / "scan.ply", ec);
    if (ec) return fail((stage / "scan.ply").string() + ": cannot move the mesh into place: " + ec.message());
    auto scan = readPly(stage / "scan.ply");
    if (!scan) return fail(scan.message());
    size_t faces = 0;
    for (const auto& m : scan->meshes)
        for (const auto& p : m.primitives) faces += p.indices.size() / 3;
    if (auto w = writeFileAtomically(stage / "report.json", std::string_view(rc::reconstructReportJson(*r, s, note, &*dense, &*fused, faces, mr))); !w)
        return fail(w.message());
    if (auto p = folder->publish(); !p) return fail(p.message());
    double coverage = 0;
    for (const auto& v : dense->views) coverage += v.coverage / double(dense->views.size());
    std::printf("depth maps: %zu photos, mean coverage %.0f %%, %.1f s; fused %zu points; scan %zu faces\n", dense->views.size(), 100 * coverage,
                dense->seconds, fused->fusedPoints, faces);
    if (mr) std::printf("%s/scan.ply: in mm, in the marker frame (+Y up, origin on the turntable under the object)\n", folder->out().string().c_str());
    if (!note.empty()) std::printf("%s/scan.ply: %s\n", folder->out().string().c_str(), note.c_str());
    return exitCode;
}

const Registrar kRegistrar{{"reconstruct", "photographs -> COLMAP structure from motion -> sparse model and dense workspace", kUsage, run}};

} // namespace
} // namespace vitrine::app
