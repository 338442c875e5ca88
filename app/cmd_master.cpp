// `vitrine master SCAN --out DIR [...]`: the master stage (pipeline/master): repair, scale and align,
// classify, bounded isotropic remeshing; writes DIR/master.glb, DIR/master.ply, DIR/report.json.
#include "args.h"
#include "command.h"
#include "master_args.h"

#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/pipeline/package/scan_colour.h"
#include "vitrine/pipeline/master/master.h"

#include <cstdio>

namespace vitrine::app {
namespace {

const std::string kUsage = std::string(R"(usage: vitrine master SCAN --out DIR [options]

Builds the master model (the scholars' replica) from a scan (.ply .obj .stl .gltf .glb):
repair -> scale/align -> classify -> isotropic remesh (distance to the scan bounded and measured).
Writes DIR/master.glb (metres), DIR/master.ply (mm, double precision) and DIR/report.json (every
figure, docs/report.md), all three or none.

  --out DIR               output folder (created if needed)
)") + std::string(masterOptionsHelp()) + R"(
Exit codes: 0 written, 1 written but the distance bound was not met, 2 bad input or usage.
)";

int run(std::span<const std::string> args) {
    std::vector<OptionSpec> spec = masterOptions();
    spec.push_back({"--out"});
    auto parsed = parseArgs(args, spec);
    auto usage = [](const std::string& msg) {
        std::fprintf(stderr, "vitrine master: %s\n", msg.c_str());
        return kExitUsage;
    };
    if (!parsed) return usage(parsed.message());
    const ParsedArgs& a = *parsed;
    if (a.positional.size() != 1) return usage("expected one SCAN file (see vitrine master --help)");
    if (!a.has("--out")) return usage("--out DIR is required");
    auto settings = parseMasterSettings(a);
    if (!settings) return usage(settings.message());
    const pipeline::master::MasterSettings& s = *settings;

    // The output folder is checked before the work (package/output_folder.h), and the master is written
    // into a staging folder that replaces it only when complete.
    const std::filesystem::path scan = a.positional[0];
    auto folder = pipeline::package::OutputFolder::open(*a.get("--out"), pipeline::package::OutputMode::Replace, std::span(&scan, 1), {},
                                                        "vitrine master");
    if (!folder) return usage(folder.message());
    auto result = pipeline::master::buildMaster(scan, s, pipeline::stderrProgress());
    if (!result) {
        std::fprintf(stderr, "vitrine master: %s\n", result.message().c_str());
        return kExitUsage;
    }
    // A textured scan colours the master's vertices from its own texture (package/scan_colour.h).
    if (auto t = pipeline::package::useScanTexture(scan, s, *result); !t) {
        std::fprintf(stderr, "vitrine master: %s\n", t.message().c_str());
        return kExitUsage;
    }
    for (const auto& warning : result->warnings) std::fprintf(stderr, "vitrine master: %s\n", warning.c_str());
    auto w = pipeline::master::writeMasterPackage(folder->dir(), *result, s);
    if (w) w = folder->publish();
    if (!w) {
        std::fprintf(stderr, "vitrine master: %s\n", w.message().c_str());
        return kExitUsage;
    }
    const auto& r = *result;
    // The dense, area-uniform figures: the ones the bound is judged by (report.json "distance", docs/report.md).
    const auto &in = r.inputToMasterDense, &out = r.masterToInputDense;
    std::printf("master: %zu -> %zu faces; input->master max %.4f mean %.4f rms %.4f mm; master->input max %.4f mm (%zu + %zu points)",
                r.readFaces, r.master.faces.size(), in.max, in.mean, in.rms, out.max, in.samples, out.samples);
    if (r.remeshed && r.remesh.maxDistance > 0)
        std::printf("; bound %.4f mm %s (%.3f %% / %.3f %% of the area beyond)", r.remesh.maxDistance, r.remesh.boundMet ? "met" : "NOT met",
                    100 * in.fractionBeyond, 100 * out.fractionBeyond);
    std::printf("; %.2f s\n", r.seconds);
    return r.remeshed && !r.remesh.boundMet ? kExitCheckFailed : kExitOk;
}

const Registrar kRegistrar({"master", "scan -> repaired, scaled, classified, remeshed master model", kUsage, run});

} // namespace
} // namespace vitrine::app
