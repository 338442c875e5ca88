// `vitrine process SCAN --out DIR`: the whole production chain for one artefact (docs/architecture.md, "The flow"):
// master -> derive -> bake (UV atlas, maps, mips) for every LoD -> pictures -> evidence -> report.html.
// It only chains the stages (each also runs alone: master, derive, bake, render); the package is built in
// a hidden staging folder beside DIR and swapped into place when complete (package/output_folder.h), so a
// failed or killed run leaves no half-written package, an earlier package is replaced only by a complete
// one, and a folder Vitrine did not make is never replaced.
#include "args.h"
#include "command.h"
#include "lod_args.h"
#include "master_args.h"
#include "pictures.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/derive/derive.h"
#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/pipeline/package/scan_colour.h"
#include "vitrine/pipeline/package/textured_lod.h"
#include "vitrine/pipeline/report/image_metrics.h"
#include "vitrine/pipeline/report/report_html.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

namespace vitrine::app {
namespace {

const std::string kUsage = std::string(R"(usage: vitrine process SCAN --out DIR [options]

The museum package of one artefact from its scan, with defaults that need no tuning:
  1. master: repair, scale/align, classify, isotropic remesh within a distance bound of the scan;
  2. derive: mid- and low-poly models by quadric decimation and a quad-dominant one (Instant
     Field-Aligned Meshes; DIR/derived/quad.obj keeps its quads), each measured against the master;
  3. bake: per LoD a UV atlas, hardened normals and baked diffuse, normal, height, gloss and occlusion
     maps with their mip chains (PNG + KTX2), exported as a textured glb;
  4. pictures of every stage from one camera, and the evidence: the low-poly model with maps is
     compared with the master (PSNR, CIEDE2000) against the low-poly model without maps;
  5. report.json (every figure, mm) and report.html (figures and pictures).
Writes DIR/master.{glb,ply}, DIR/derived/*.glb, DIR/textures/*, DIR/pictures/*.png, DIR/report.{json,html}.

  --out DIR               the package folder: a new or empty folder, or an earlier package, which is
                          replaced only once the new one is complete (a folder of other files, or one
                          holding the scan, is refused before any work)
  --lod NAME:N,...        derived levels (default mid,low,quad with the master's recommended budgets;
                          quad: as many faces as low's triangles; see vitrine derive --help)
  --size auto|N           texture side of every LoD's maps (default auto: A_n <= 2^(2n)/100 F_r)
  --picture-size N        pictures' side in pixels (default 768; 0: no pictures and no evidence)
)") + std::string(masterOptionsHelp()) + R"(
Exit codes: 0 written; 1 written but a check failed (the master's distance bound, a LoD budget, or maps
that make the low-poly model look worse than without them, by 1 dB PSNR); 2 bad input or usage (nothing written).
)";

using Clock = std::chrono::steady_clock;

void step(int n, int total, const char* what) { std::fprintf(stderr, "[%d/%d] %s\n", n, total, what); }

// DIR/master_deviation.glb, the restorers' view of the master: the scan (repaired, scaled, aligned)
// coloured by the master's signed distance from it, at the scale of the remesh's bound (saturated
// colour: at the bound), with the scale in asset.extras.vitrine_deviation. Returns the range (mm).
Result<double> writeMasterDeviation(const std::filesystem::path& dir, const pipeline::master::MasterResult& m) {
    const double range = m.remesh.maxDistance > 0 ? m.remesh.maxDistance : std::max({m.inputToMaster.max, m.masterToInput.max, 1e-3});
    auto map = pipeline::derive::deviationColourMapOnReference(m.input, m.master, range);
    if (!map) return map.error();
    if (auto w = pipeline::derive::writeModelGlb(dir / "master_deviation.glb", *map, "master_deviation", m.sourcePath, 0.0, range); !w)
        return w.error();
    char section[256];
    std::snprintf(section, sizeof section,
                  R"J({"file": "master_deviation.glb", "range_mm": %.9g, "mesh": "the scan, coloured by the master's signed distance from it (blue: inside, red: outside)"})J",
                  range);
    if (auto w = pipeline::package::mergeReportSection(dir, "master_deviation", section); !w) return w.error();
    return range;
}

int run(std::span<const std::string> args) {
    std::vector<OptionSpec> spec = masterOptions();
    for (const char* o : {"--out", "--lod", "--size", "--picture-size"}) spec.push_back({o});
    auto parsed = parseArgs(args, spec);
    auto usage = [](const std::string& msg) {
        std::fprintf(stderr, "vitrine process: %s\n", msg.c_str());
        return kExitUsage;
    };
    if (!parsed) return usage(parsed.message() + " (see vitrine process --help)");
    const ParsedArgs& a = *parsed;
    if (a.positional.size() != 1) return usage("expected one SCAN file (see vitrine process --help)");
    if (!a.has("--out")) return usage("--out DIR is required");
    auto masterSettings = parseMasterSettings(a);
    if (!masterSettings) return usage(masterSettings.message());
    pipeline::derive::DeriveSettings deriveSettings;
    deriveSettings.lods.push_back({pipeline::derive::kQuadLevel, 0}); // mid, low and the quad-dominant level
    if (auto l = a.get("--lod")) {
        auto lods = parseLodList(*l);
        if (!lods) return usage(lods.message());
        deriveSettings.lods = *lods;
    }
    pipeline::package::TexturedLodSettings bakeSettings;
    if (auto v = a.get("--size"); v && *v != "auto") {
        auto n = parseInt(*v, "--size");
        if (!n) return usage(n.message());
        if (*n < 16 || *n > 16384 || (*n & (*n - 1)) != 0) return usage("--size must be auto or a power of two in [16, 16384]");
        bakeSettings.size = *n;
    }
    int pictureSize = 768;
    if (auto v = a.get("--picture-size")) {
        auto n = parseInt(*v, "--picture-size");
        if (!n) return usage(n.message());
        if (*n != 0 && (*n < 64 || *n > 4096)) return usage("--picture-size must be 0 or in [64, 4096]");
        pictureSize = *n;
    }
    const std::filesystem::path scan = a.positional[0];
    // Every argument is checked before any work: the output folder too (output_folder.h: only a new, an
    // empty or an earlier package folder may be replaced, never one holding the scan).
    auto folder = pipeline::package::OutputFolder::open(*a.get("--out"), pipeline::package::OutputMode::Replace,
                                                        std::span(&scan, 1), {}, "vitrine process");
    if (!folder) return usage(folder.message());
    const std::filesystem::path stage = folder->dir(); // the hidden staging folder the package is built in
    std::error_code ec;
    std::filesystem::create_directories(stage / "pictures", ec);
    if (ec) return usage(stage.string() + ": cannot create the staging folder: " + ec.message());
    const auto t0 = Clock::now();
    const int steps = pictureSize > 0 ? 5 : 4;
    bool checksPassed = true;
    auto progress = pipeline::stderrProgress();

    step(1, steps, "master model");
    auto master = pipeline::master::buildMaster(scan, *masterSettings, progress);
    if (!master) return usage(master.message());
    // A textured scan colours the master's vertices and every level's diffuse map from its own texture.
    if (auto t = pipeline::package::useScanTexture(scan, *masterSettings, *master, &bakeSettings.bake); !t) return usage(t.message());
    for (const auto& w : master->warnings) std::fprintf(stderr, "vitrine process: %s\n", w.c_str());
    if (auto w = pipeline::master::writeMasterPackage(stage, *master, *masterSettings); !w) return usage(w.message());
    checksPassed &= !master->remeshed || master->remesh.boundMet;
    std::optional<double> masterDeviationRange;
    if (master->remeshed) { // without a remesh the master is the repaired scan itself
        auto r = writeMasterDeviation(stage, *master);
        if (!r) return usage(r.message());
        masterDeviationRange = *r;
    }

    step(2, steps, "derived models");
    const auto masterGlb = stage / "master.glb";
    auto derived = pipeline::derive::deriveModels(masterGlb, stage, deriveSettings, progress);
    if (!derived) return usage(derived.message());
    if (auto w = pipeline::derive::writeDerivedPackage(stage, *derived, deriveSettings); !w) return usage(w.message());
    for (const auto& l : derived->lods) checksPassed &= l.decimate.reachedBudget;

    // Pictures of the untextured models come before the bake replaces derived/<lod>.glb.
    std::vector<pipeline::report::Picture> pictures;
    PictureCamera camera;
    std::optional<ImageData> masterPicture, lowPlain;
    std::string evidenceReference = "pictures/master.png"; // what the derived models' pictures are compared with
    // The evidence is shown on the lightest level.
    const std::string evidenceLod =
        std::min_element(derived->lods.begin(), derived->lods.end(), [](const auto& x, const auto& y) { return x.mesh.faces.size() < y.mesh.faces.size(); })
            ->spec.name;
    if (pictureSize > 0) {
        step(3, steps, "pictures of the scan, the master and the derived models");
        asset::Bounds b;
        for (const auto& p : master->master.positions) b.extend(glm::vec3(p));
        camera = pictureCameraFor(b, pictureSize);
        auto shoot = [&](const std::filesystem::path& model, const std::string& file, PictureStyle style, const std::string& caption,
                         const std::string& section, double unit = 1.0) -> Result<ImageData> {
            auto image = renderPicture(model, stage / "pictures" / file, camera, style, unit);
            if (image) pictures.push_back({"pictures/" + file, caption, section});
            return image;
        };
        if (auto r = shoot(scan, "scan.png", PictureStyle::Shaded, "the scan as read (" + std::to_string(master->readFaces) + " faces)",
                           "Scan and master", masterSettings->read.unitToMm);
            !r)
            return usage(r.message());
        auto m = shoot(masterGlb, "master.png", PictureStyle::Shaded,
                       "master model (" + std::to_string(master->master.faces.size()) + " faces)", "Scan and master");
        if (!m) return usage(m.message());
        masterPicture = std::move(*m);
        // A textured scan: the evidence's reference is the scan with its texture, not the master (package/scan_colour.h).
        auto reference = pipeline::package::texturedScanReference(scan, *masterSettings, *master);
        if (!reference) return usage(reference.message());
        if (*reference) {
            evidenceReference = "pictures/scan_textured.png";
            auto r = renderPicture(**reference, scan.string(), stage / evidenceReference, camera, PictureStyle::Shaded);
            if (!r) return usage(r.message());
            masterPicture = std::move(*r);
            pictures.push_back({evidenceReference, "the scan with its texture, in the master's frame and material (the evidence's reference)", "Scan and master"});
        }
        if (masterDeviationRange) {
            char caption[160];
            std::snprintf(caption, sizeof caption, "the master's signed deviation from the scan, blue -%.3g mm, white 0, red +%.3g mm (the bound)",
                          *masterDeviationRange, *masterDeviationRange);
            if (auto r = shoot(stage / "master_deviation.glb", "master_deviation.png", PictureStyle::Colours, caption, "Scan and master"); !r)
                return usage(r.message());
        }
        for (const auto& l : derived->lods) {
            const auto lod = stage / "derived" / (l.spec.name + ".glb");
            auto plain = shoot(lod, l.spec.name + "_nomaps.png", PictureStyle::Shaded,
                               l.spec.name + " (" + std::to_string(l.mesh.faces.size()) + " triangles) without maps", "Derived models");
            if (!plain) return usage(plain.message());
            if (l.spec.name == evidenceLod) lowPlain = std::move(*plain);
            char caption[160];
            std::snprintf(caption, sizeof caption, "%s: signed deviation from the master, blue -%.3g mm, white 0, red +%.3g mm",
                          l.spec.name.c_str(), l.colourRangeMm, l.colourRangeMm);
            if (auto r = shoot(stage / "derived" / (l.spec.name + "_deviation.glb"), l.spec.name + "_deviation.png",
                               PictureStyle::Colours, caption, "Derived models");
                !r)
                return usage(r.message());
        }
    }

    step(pictureSize > 0 ? 4 : 3, steps, "UV atlas and baked maps");
    std::vector<pipeline::package::TexturedLodResult> baked;
    bakeSettings.masterTriangles = master->master.faces.size();
    // Auto is decided on the master (uv::choosePartition): once here, not again for every level.
    if (bakeSettings.atlas.partition == pipeline::uv::Partition::Auto)
        bakeSettings.atlas.partition = pipeline::uv::choosePartition(master->master, bakeSettings.atlas.featureAngleDeg);
    for (const auto& l : derived->lods) {
        auto r = pipeline::package::bakeTexturedLod(master->master, l.mesh, l.spec.name, stage, bakeSettings, progress);
        if (!r) return usage(r.message());
        baked.push_back(std::move(*r));
    }
    if (auto w = pipeline::package::mergeBakeSection(stage, baked, bakeSettings); !w) return usage(w.message());

    if (pictureSize > 0) {
        step(5, steps, "pictures of the textured models and the evidence");
        std::optional<ImageData> lowMaps;
        for (const auto& l : derived->lods) {
            const auto glb = stage / "derived" / (l.spec.name + ".glb");
            const auto file = l.spec.name + "_maps.png";
            if (auto image = renderPicture(glb, stage / "pictures" / file, camera, PictureStyle::Shaded); !image) return usage(image.message());
            pictures.push_back({"pictures/" + file, l.spec.name + " with its baked maps", "Textured models"});
            for (const char* map : {"diffuse", "normal", "height", "gloss", "occlusion"})
                pictures.push_back({"textures/" + l.spec.name + "_" + map + ".png", l.spec.name + " " + map + " map (level 0)", "Maps"});
            if (l.spec.name != evidenceLod) continue;
            // The evidence render leaves the occlusion map out: the renderer computes no ambient occlusion for the
            // master it is compared with, so the baked occlusion would count as a difference although it is the
            // master's own. Every other map is used.
            auto scene = readScene(glb);
            if (!scene) return usage(scene.message());
            for (auto& m : scene->materials) m.occlusionTexture = {};
            const auto evidenceFile = l.spec.name + "_maps_evidence.png";
            auto image = renderPicture(*scene, glb.string(), stage / "pictures" / evidenceFile, camera, PictureStyle::Shaded);
            if (!image) return usage(image.message());
            pictures.push_back({"pictures/" + evidenceFile, l.spec.name + " with its maps but no occlusion map (the evidence render)",
                                "Textured models"});
            lowMaps = std::move(*image);
        }
        auto without = pipeline::report::compareForeground(*masterPicture, *lowPlain);
        auto with = pipeline::report::compareForeground(*masterPicture, *lowMaps);
        if (!without || !with) return usage("evidence: " + (!without ? without.message() : with.message()));
        const bool closer = with->psnrDb > without->psnrDb && with->meanDeltaE00 <= without->meanDeltaE00;
        // A quality check: maps that make the model look worse than no maps at all (1 dB) mean a bad bake. A
        // low-poly model that already matches (a machined part whose flat faces it keeps) may gain nothing.
        // Above 45 dB both renders are indistinguishable: no loss counts there.
        const bool hurt = with->psnrDb < std::min(without->psnrDb, 45.0) - 1.0;
        checksPassed &= !hurt;
        auto entry = [&](const std::string& model, const std::string& image, const pipeline::report::ImageComparison& c) {
            char b[512];
            // Identical images have an infinite PSNR, which JSON cannot hold: it is written as 999.
            std::snprintf(b, sizeof b,
                          R"({"model": "%s", "image": "%s", "reference": "%s", "psnr_db": %.3f, "mean_delta_e00": %.4f, "p95_delta_e00": %.4f, "pixels": %zu})",
                          model.c_str(), image.c_str(), evidenceReference.c_str(), std::min(c.psnrDb, 999.0), c.meanDeltaE00, c.p95DeltaE00, c.pixels);
            return std::string(b);
        };
        char cam[256];
        std::snprintf(cam, sizeof cam, R"({"azimuth_deg": %.1f, "elevation_deg": %.1f, "distance_mm": %.3f, "size_px": %d})", camera.azimuthDeg,
                      camera.elevationDeg, camera.distanceMm, camera.size);
        const std::string evidence = std::string(R"({"lod": ")") + evidenceLod + R"(", "camera": )" + cam +
                                     R"(, "lighting": "default studio: pi-lux key light, uniform environment 0.25", "metric": "foreground pixels (either image differs from the background); PSNR on sRGB-encoded RGB; CIEDE2000 on CIELAB D65", "comparisons": [)" +
                                     entry(evidenceLod + " without maps", "pictures/" + evidenceLod + "_nomaps.png", *without) + ", " +
                                     entry(evidenceLod + " with maps", "pictures/" + evidenceLod + "_maps_evidence.png", *with) +
                                     "], \"maps_bring_closer\": " + (closer ? "true" : "false") + ", \"maps_hurt\": " + (hurt ? "true" : "false") +
                                     ", \"note\": \"the with-maps render leaves out the occlusion map: the master is rendered without ambient occlusion\"}";
        if (auto w = pipeline::package::mergeReportSection(stage, "evidence", evidence); !w) return usage(w.message());
        std::printf("evidence (%s vs %s): without maps PSNR %.2f dB, mean dE00 %.3f; with maps PSNR %.2f dB, mean dE00 %.3f%s\n",
                    evidenceLod.c_str(), evidenceReference == "pictures/master.png" ? "master" : "the textured scan", without->psnrDb, without->meanDeltaE00, with->psnrDb, with->meanDeltaE00,
                    hurt ? "  (the maps make it WORSE: check the bake)" : closer ? "" : "  (no gain: the low-poly model already matches)");
    }
    char total[64];
    std::snprintf(total, sizeof total, "%.3f", std::chrono::duration<double>(Clock::now() - t0).count());
    if (auto w = pipeline::package::mergeReportSection(stage, "process", std::string(R"({"seconds": )") + total + "}"); !w)
        return usage(w.message());
    if (auto w = pipeline::report::writeReportHtml(stage, pictures); !w) return usage(w.message());
    if (auto w = folder->publish(); !w) return usage(w.message());
    const std::filesystem::path& out = folder->out();

    std::printf("master: %zu -> %zu faces, scan -> master max %.4f mm, master -> scan max %.4f mm\n", master->readFaces,
                master->master.faces.size(), master->inputToMaster.max, master->masterToInput.max);
    for (size_t i = 0; i < derived->lods.size(); ++i) {
        const auto& l = derived->lods[i];
        const auto& b = baked[i];
        std::printf("%-5s %7zu triangles, RMS %.4f mm, Hausdorff %.4f mm; maps %d px, %zu charts, fill %.1f %%, %zu misses\n",
                    l.spec.name.c_str(), l.mesh.faces.size(), l.deviation.rms, l.deviation.hausdorff, b.atlas.textureSize,
                    size_t(b.atlas.charts), 100.0 * b.atlas.fillRate, size_t(b.bake.misses));
    }
    std::printf("package %s (report.html) in %s s\n", out.string().c_str(), total);
    return checksPassed ? kExitOk : kExitCheckFailed;
}

const Registrar kRegistrar({"process", "scan -> master, derived models, baked maps, pictures and report (the whole chain)", kUsage, run});

} // namespace
} // namespace vitrine::app
