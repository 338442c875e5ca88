// `runProcess` (process.h): the output folder, then the photographs' stages when the input is photos, then
// the scan chain, then the report's page, then the atomic publish.
#include "process_internal.h"

#include "vitrine/atomic_file.h"
#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/pipeline/package/package_size.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>

namespace vitrine::pipeline::process {

Settings::Settings() {
    derive.lods.push_back({derive::kQuadLevel, 0}); // mid, low and the quad-dominant level
}

namespace detail {

std::string jsonString(const std::string& s) { return nlohmann::json(s).dump(); }

} // namespace detail

namespace {

namespace fs = std::filesystem;
using namespace detail;
using Clock = std::chrono::steady_clock;

// The photos as report.json's `source` names them: their folder when they share one, else how many.
std::string photosSource(const std::vector<fs::path>& photos) {
    if (photos.empty()) return "no photos";
    const fs::path dir = photos.front().parent_path();
    for (const auto& p : photos)
        if (p.parent_path() != dir) return std::to_string(photos.size()) + " photos";
    return std::to_string(photos.size()) + " photos in " + (dir.empty() ? std::string(".") : dir.string());
}

// The photographs' stages: calibration, noise and correction, the reconstruction, the turntable cut. Fills
// `chain` with the scan they made and their report sections and pictures.
Result<void> runPhotoStages(const Inputs& inputs, const fs::path& stage, const Settings& settings, const Callbacks& callbacks, Steps& steps,
                            ProcessResult& result, ScanChainInput& chain, master::MasterSettings& masterSettings) {
    const PhotoSettings& ps = settings.photos;
    steps.next("colour calibration, noise and correction of the photos");
    auto prep = preparePhotos(inputs.photos, stage, ps, callbacks);
    if (!prep) return prep.error();
    if (!prep->calibrated) failCheck(result, "colour: no ColorChecker found and no --chart given; the photos are not colour-calibrated");
    result.lines.insert(result.lines.end(), prep->lines.begin(), prep->lines.end());
    chain.sections = prep->sections;
    chain.pictures = prep->pictures;

    steps.next("reconstruction: COLMAP structure from motion, markers, our multi-view stereo, fusion, Poisson");
    const fs::path workspace = stage / "reconstruction";
    auto rec = reconstruct::runReconstruction(prep->corrected, workspace, ps.reconstruct, callbacks.progress);
    if (!rec) return rec.error();
    result.lines.insert(result.lines.end(), rec->lines.begin(), rec->lines.end());
    if (!rec->scaled) {
        failCheck(result, "reconstruction: " + rec->note);
        warn(callbacks, rec->note);
    }
    const nlohmann::json report = nlohmann::json::parse(rec->reportJson, nullptr, false);
    if (report.is_discarded() || !report.contains("reconstruct")) return makeError((workspace / "report.json").string() + ": not the reconstruction's report (internal)");
    chain.sections.push_back({"reconstruct", report["reconstruct"].dump()});

    chain.scan = rec->scanPly;
    chain.source = photosSource(inputs.photos) + ", reconstructed: reconstruction/scan.ply";
    if (ps.cutTurntable && rec->markers) {
        const double height = std::max(ps.cutMinMm, ps.cutPlaneRmsFactor * rec->markers->planeRmsMm);
        auto cut = cutTurntable(rec->scanPly, workspace / "object.ply", height, ps.cutScrapFactor);
        if (!cut) return cut.error();
        chain.scan = workspace / "object.ply";
        chain.source = photosSource(inputs.photos) + ", reconstructed, the turntable cut away: reconstruction/object.ply";
        chain.sections.push_back(
            {"turntable_cut",
             format(R"({"file": "reconstruction/object.ply", "height_mm": %.4f, "faces_kept": %zu, "faces_removed": %zu, "scraps_removed": %zu, "scrap_faces_removed": %zu, "rule": "faces whose centroid is under max(%.3g mm, %.3g x the markers' plane rms) above the marker plane, then the islands whose top is under %.3g x that height"})",
                    cut->heightMm, cut->kept, cut->removed, cut->scraps, cut->scrapFaces, ps.cutMinMm, ps.cutPlaneRmsFactor, ps.cutScrapFactor)});
        result.lines.push_back(format("turntable cut at %.2f mm above the marker plane: %zu faces kept, %zu removed (%zu of them in %zu scraps of the turntable)",
                                      cut->heightMm, cut->kept, cut->removed, cut->scrapFaces, cut->scraps));
    } else if (ps.cutTurntable) {
        result.lines.push_back("turntable not cut: without the markers' frame the turntable's plane is not known");
    }
    // The reconstruction's unit is known: mm in the marker frame, or the structure from motion's arbitrary one,
    // which the master's units check cannot judge (that is reported as a failed check above, not refused).
    masterSettings.read.unitToMm = 1.0;
    masterSettings.unitsExplicit = true;

    if (!ps.projectColour)
        chain.sections.push_back(
            {"texture", format(R"J({"source": "the master's vertex colours (from the reconstruction's colour-corrected photos, through fusion)", "projection": "%s"})J",
                               "off (--diffuse vertices)")});
    if (ps.projectColour) {
        auto state = std::make_shared<ProjectionState>();
        chain.colourFor = [workspace, projection = ps.projection, every = ps.heldOutEvery, progress = callbacks.progress,
                           state](master::MasterResult& m, std::string* json) -> Result<std::shared_ptr<const bake::SurfaceColour>> {
            return projectedColour(workspace, m, projection, every, json, progress, state.get());
        };
        chain.heldOut = [state](const fs::path& stage, const fs::path& glb, PictureRenderer& renderer, std::vector<report::Picture>& pictures,
                                           ProcessResult& r) -> Result<std::string> {
            if (!state->projection || state->heldOut.empty()) return std::string();
            return heldOutEvidence(stage, glb, *state, renderer, pictures, r);
        };
    }
    return {};
}

std::string processSection(const Inputs& inputs, const Settings& settings, const ProcessResult& r, double seconds) {
    std::string failed;
    for (size_t i = 0; i < r.failedChecks.size(); ++i) failed += (i ? ", " : "") + jsonString(r.failedChecks[i]);
    const bool photos = inputs.kind == Inputs::Kind::Photos;
    return format(R"({"input": "%s", "photos_given": %zu, "diffuse_from": "%s", "checks_passed": %s, "failed_checks": [%s], "seconds": %.3f})",
                  photos ? "photos" : "scan", photos ? inputs.photos.size() : size_t(0),
                  photos && settings.photos.projectColour ? "the photos (texture/projective.h)" : "the master's vertex colours",
                  r.checksPassed ? "true" : "false", failed.c_str(), seconds);
}

// The run's own section, `process`, and report.json's top level describing the whole run, not the master
// stage that wrote it first (issue 17): `stage` is "process" and `seconds` the run's (the master's own move
// to master.seconds). One read and one write of the report.
Result<void> finishReport(const fs::path& stage, const std::string& processJson, double seconds) {
    const fs::path file = stage / "report.json";
    auto bytes = readFile(file, size_t(64) << 20);
    if (!bytes) return bytes.error();
    nlohmann::json r = nlohmann::json::parse(bytes->begin(), bytes->end(), nullptr, false);
    if (r.is_discarded() || !r.is_object()) return makeError(file.string() + ": not a JSON object (internal)");
    r["process"] = nlohmann::json::parse(processJson);
    if (r.contains("seconds") && r["master"].is_object()) r["master"]["seconds"] = r["seconds"];
    r["stage"] = "process";
    r["seconds"] = seconds;
    const std::string text = r.dump(2) + "\n";
    return writeFileAtomically(file, std::string_view(text));
}

} // namespace

Result<ProcessResult> runProcess(const Inputs& inputs, const fs::path& out, const Settings& settings, PictureRenderer* renderer,
                                 const Callbacks& callbacks) {
    const auto t0 = Clock::now();
    if (settings.pictureSize > 0 && !renderer) return makeError("vitrine process: pictures asked for without a renderer (internal)");
    std::vector<fs::path> inputPaths;
    if (inputs.kind == Inputs::Kind::Scan) inputPaths.push_back(inputs.scan);
    else {
        if (inputs.photos.empty()) return makeError("vitrine process: no photos given");
        inputPaths = inputs.photos;
        if (settings.photos.chart) inputPaths.push_back(*settings.photos.chart);
    }
    // Every input is checked against the output folder before any work (output_folder.h: only a new, an empty
    // or an earlier package folder may be replaced, never one holding an input).
    auto folder = package::OutputFolder::open(out, package::OutputMode::Replace, inputPaths, {}, "vitrine process");
    if (!folder) return folder.error();
    const fs::path stage = folder->dir();

    ProcessResult result;
    ScanChainInput chain;
    master::MasterSettings masterSettings = settings.master;
    Steps steps{0, scanChainSteps(settings), &callbacks};
    if (inputs.kind == Inputs::Kind::Scan) {
        chain.scan = inputs.scan;
        chain.scanUnitToMm = masterSettings.read.unitToMm;
    } else {
        steps.total += 2;
        if (auto r = runPhotoStages(inputs, stage, settings, callbacks, steps, result, chain, masterSettings); !r) return r.error();
    }
    std::vector<report::Picture> pictures;
    if (auto r = runScanChain(stage, chain, masterSettings, settings, renderer, callbacks, steps, result, pictures); !r) return r.error();

    // The package's weight, once every file but the report is written (package_size.h, docs/report.md).
    auto size = package::measurePackage(stage, {"low", "mid"});
    if (!size) return size.error();
    if (auto w = package::mergeReportSection(stage, "size", package::packageSizeJson(*size)); !w) return w.error();
    for (const auto& web : size->web)
        result.lines.push_back(format("web download of %s (glb + its KTX2 files): %.2f MB", web.lod.c_str(), double(web.bytes) / 1e6));
    result.lines.push_back(format("package: %zu files, %.2f MB (report.json and report.html not counted)", size->files.size(),
                                  double(size->totalBytes) / 1e6));

    result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (auto w = finishReport(stage, processSection(inputs, settings, result, result.seconds), result.seconds); !w) return w.error();
    std::vector<report::ReportFile> files;
    for (const auto& [path, bytes] : size->files) files.push_back({path, bytes});
    if (auto w = report::writeReportHtml(stage, pictures, files); !w) return w.error();
    if (auto w = folder->publish(); !w) return w.error();
    result.out = folder->out();
    return result;
}

} // namespace vitrine::pipeline::process
