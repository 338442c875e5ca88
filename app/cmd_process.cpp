// `vitrine process SCAN --out DIR` and `vitrine process PHOTOS... --out DIR`: the whole production chain for
// one artefact (docs/architecture.md, "The flow"). The chain is pipeline/process (process.h); this file parses
// the options into its Settings, gives it the renderer for the pictures, and maps the result to an exit code.
#include "args.h"
#include "command.h"
#include "lod_args.h"
#include "master_args.h"
#include "pictures.h"
#include "reconstruct_args.h"

#include "vitrine/pipeline/process/process.h"

#include <cstdio>

namespace vitrine::app {
namespace {

namespace pp = pipeline::process;

const std::string kUsage = std::string(R"(usage: vitrine process SCAN --out DIR [options]
       vitrine process PHOTOS... --out DIR [options]

The museum package of one artefact, with defaults that need no tuning. The positional arguments decide
the input: one mesh file (.ply .obj .stl .glb .gltf) is a scan; image files (.jpg .png .tif .bmp .ppm) and
folders of them (not their subfolders) are photographs. A scan mixed with photos is refused.

From PHOTOS, first:
  a. colour: the ColorChecker shot is found among the photos by chart detection (or given with --chart),
     the camera is calibrated against it (CIEDE2000 report), and every photo is corrected into
     DIR/photos/NAME.tif (8-bit sRGB); a photo showing the chart is the calibration's and is not
     reconstructed, unless the chart is in most photos. The noise of every photo is measured (Immerkaer's
     estimate, 8-bit codes) and, when the median is above 2.6 codes (one pixel's noise at 1 dE00 at mid
     grey), the photos are denoised with CBM3D before the correction;
  b. reconstruct, as `vitrine reconstruct` does (COLMAP structure from motion, the ArUco markers' scale
     and frame, our multi-view stereo, fusion, Poisson) into DIR/reconstruction/ (scan.ply in mm); the
     turntable is cut away (DIR/reconstruction/object.ply) and the rest goes on as for a scan, with the
     diffuse maps and the master's vertex colours projected from the corrected photos, the capture's
     shading divided out (every 8th photo held out, for the evidence).
Then, from the scan:
  1. master: repair, scale/align, classify, isotropic remesh within a distance bound of the scan;
  2. derive: mid- and low-poly models by quadric decimation and a quad-dominant one (Instant
     Field-Aligned Meshes; DIR/derived/quad.obj keeps its quads), each measured against the master;
  3. bake: per LoD a UV atlas, hardened normals and baked diffuse, normal, height, gloss and occlusion
     maps with their mip chains (PNG + Zstandard KTX2; gloss and occlusion packed into one ORM map),
     exported as a textured glb;
  4. pictures of every stage from one camera, and the evidence: the low-poly model with maps is
     compared with the master (PSNR, CIEDE2000) against the low-poly model without maps; from photos
     also the held-out photos against the textured model rendered from their cameras;
  5. report.json (every figure, mm; "size": every file's bytes and the web download of low and mid;
     from photos also "colour", "noise", "reconstruct" and "turntable_cut", "texture", "held_out")
     and report.html (figures and pictures).
Writes DIR/master.{glb,ply}, DIR/derived/*.glb, DIR/textures/*, DIR/pictures/*.png, DIR/report.{json,html}.

  --out DIR               the package folder: a new or empty folder, or an earlier package, which is
                          replaced only once the new one is complete (a folder of other files, or one
                          holding the scan or a photo, is refused before any work)
  --lod NAME:N,...        derived levels (default mid,low,quad with the master's recommended budgets;
                          quad: as many faces as low's triangles; see vitrine derive --help)
  --size auto|N           texture side of every LoD's maps (default auto: A_n <= 2^(2n)/100 F_r)
  --picture-size N        pictures' side in pixels (default 768; 0: no pictures and no evidence)
)") + std::string(masterOptionsHelp()) + R"(
options for PHOTOS (the master's --scale and --units do not apply to them):
  --chart IMAGE           the ColorChecker shot to calibrate with (no search among the photos); an
                          image in which no chart is found is refused
  --denoise auto|on|off   CBM3D before the correction: auto (default) when the median noise estimate
                          is above 2.6 codes (8-bit), on, or off
  --keep-turntable        keep the turntable in the master (default: cut away what is less than
                          max(2 mm, 3 x the markers' plane rms) above the marker plane, and the
                          islands left whose top stays under 3 x that height: turntable scraps)
  --diffuse photos|vertices  the diffuse maps from the photos projected onto the master, or from the
                          master's vertex colours (default: photos)
  --marker-scale A:B=MM   the measured distance between the centres of markers A and B (reconstruct's --scale)
  --max-image-size N, --sources N, --max-features N, --threads N, --matcher exhaustive|sequential,
  --min-registered F, --colmap PATH, --markers aruco:DICT[:SIZE_MM]
                          as for vitrine reconstruct (see vitrine reconstruct --help; default
                          --max-image-size 1000, --markers aruco:4X4_50:40)

Exit codes: 0 written; 1 written but a check failed (the master's distance bound, a LoD budget, maps that
make the low-poly model look worse than without them by 1 dB PSNR; from photos also: no ColorChecker
found and no --chart given, so the photos went on uncalibrated, or no markers found, so the model is not
in mm); 2 bad input or usage (no photos, an unreadable or missing photo, a scan mixed with photos, a
--chart image without a chart, photos that do not register; nothing written).
)";

int usage(const std::string& msg) {
    std::fprintf(stderr, "vitrine process: %s\n", msg.c_str());
    return kExitUsage;
}

// The options that only photographs take, and the master's that only a scan takes.
Result<void> parsePhotoOptions(const ParsedArgs& a, bool photos, pp::PhotoSettings& ps) {
    const std::vector<std::string> photoOnly = {"--chart", "--denoise", "--keep-turntable", "--diffuse", "--marker-scale", "--max-image-size",
                                                "--sources", "--max-features", "--threads", "--matcher", "--min-registered", "--colmap", "--markers"};
    if (!photos) {
        for (const auto& o : photoOnly)
            if (a.has(o)) return makeError(o + " applies to PHOTOS only; the input is a scan");
        return {};
    }
    for (const char* o : {"--scale", "--units"})
        if (a.has(o))
            return makeError(std::string(o) + " applies to a SCAN only; the reconstruction from photos is in mm from its markers" +
                             (std::string(o) == "--scale" ? " (give their known distance with --marker-scale A:B=MM)" : ""));
    if (auto c = a.get("--chart")) ps.chart = *c;
    if (auto d = a.get("--denoise")) {
        if (*d == "auto") ps.denoise = pp::DenoiseMode::Auto;
        else if (*d == "on") ps.denoise = pp::DenoiseMode::On;
        else if (*d == "off") ps.denoise = pp::DenoiseMode::Off;
        else return makeError("--denoise must be auto, on or off");
    }
    ps.cutTurntable = !a.has("--keep-turntable");
    if (auto d = a.get("--diffuse")) {
        if (*d == "vertices") ps.projectColour = false;
        else if (*d == "photos") ps.projectColour = true;
        else
            return makeError("--diffuse must be photos or vertices");
    }
    return parseReconstructOptions(a, ps.reconstruct, "--marker-scale");
}

int run(std::span<const std::string> args) {
    std::vector<OptionSpec> spec = masterOptions();
    for (const char* o : {"--out", "--lod", "--size", "--picture-size", "--chart", "--denoise", "--diffuse"}) spec.push_back({o});
    spec.push_back({"--keep-turntable", false});
    for (const auto& o : reconstructOptions("--marker-scale")) spec.push_back(o);
    auto parsed = parseArgs(args, spec);
    if (!parsed) return usage(parsed.message() + " (see vitrine process --help)");
    const ParsedArgs& a = *parsed;
    if (a.positional.empty()) return usage("expected one SCAN file or the PHOTOS (see vitrine process --help)");
    if (!a.has("--out")) return usage("--out DIR is required");
    pp::Settings s;
    auto masterSettings = parseMasterSettings(a);
    if (!masterSettings) return usage(masterSettings.message());
    s.master = *masterSettings;
    if (auto l = a.get("--lod")) {
        auto lods = parseLodList(*l);
        if (!lods) return usage(lods.message());
        s.derive.lods = *lods;
    }
    if (auto v = a.get("--size"); v && *v != "auto") {
        auto n = parseInt(*v, "--size");
        if (!n) return usage(n.message());
        if (*n < 16 || *n > 16384 || (*n & (*n - 1)) != 0) return usage("--size must be auto or a power of two in [16, 16384]");
        s.bake.size = *n;
    }
    if (auto v = a.get("--picture-size")) {
        auto n = parseInt(*v, "--picture-size");
        if (!n) return usage(n.message());
        if (*n != 0 && (*n < 64 || *n > 4096)) return usage("--picture-size must be 0 or in [64, 4096]");
        s.pictureSize = *n;
    }
    // What the positional arguments are is decided before anything is read or written.
    const std::vector<std::filesystem::path> positional(a.positional.begin(), a.positional.end());
    auto inputs = pp::classifyInputs(positional);
    if (!inputs) return usage(inputs.message());
    if (auto r = parsePhotoOptions(a, inputs->kind == pp::Inputs::Kind::Photos, s.photos); !r) return usage(r.message());

    OffscreenPictures renderer;
    pp::Callbacks callbacks;
    callbacks.progress = pipeline::stderrProgress();
    callbacks.step = [](int n, int total, const std::string& what) { std::fprintf(stderr, "[%d/%d] %s\n", n, total, what.c_str()); };
    callbacks.warn = [](const std::string& m) { std::fprintf(stderr, "vitrine process: %s\n", m.c_str()); };
    auto r = pp::runProcess(*inputs, *a.get("--out"), s, &renderer, callbacks);
    if (!r) return usage(r.message());
    for (const auto& line : r->lines) std::printf("%s\n", line.c_str());
    for (const auto& why : r->failedChecks) std::printf("check failed: %s\n", why.c_str());
    std::printf("package %s (report.html) in %.3f s\n", r->out.string().c_str(), r->seconds);
    return r->checksPassed ? kExitOk : kExitCheckFailed;
}

const Registrar kRegistrar({"process", "scan or photographs -> master, derived models, baked maps, pictures and report (the whole chain)", kUsage,
                            run});

} // namespace
} // namespace vitrine::app
