// The scan chain of `vitrine process` (process_internal.h), moved here from app/cmd_process.cpp:
// master -> derive -> pictures of the untextured models -> bake (UV atlas, maps, mips) for every LoD ->
// pictures of the textured models -> evidence -> report.json, report.html. Each stage also runs alone
// (vitrine master, derive, bake, render); this file only chains them inside the staging folder.
#include "process_internal.h"

#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/pipeline/package/scan_colour.h"

#include <algorithm>
#include <optional>

namespace vitrine::pipeline::process::detail {

namespace fs = std::filesystem;

int scanChainSteps(const Settings& settings) { return settings.pictureSize > 0 ? 5 : 3; }

namespace {

// The renders of one package: every picture from the one camera, each added to the report's list.
struct Shooter {
    PictureRenderer* renderer = nullptr;
    fs::path stage;
    PictureCamera camera;
    std::vector<report::Picture>* pictures = nullptr;

    Result<ImageData> scene(const asset::Scene& scene, const std::string& name, const std::string& file, PictureStyle style,
                            const std::string& caption, const std::string& section) {
        auto image = renderer->render(scene, name, stage / "pictures" / file, camera, style);
        if (image) pictures->push_back({"pictures/" + file, caption, section});
        return image;
    }
    Result<ImageData> model(const fs::path& model, const std::string& file, PictureStyle style, const std::string& caption,
                            const std::string& section, double unitToMm = 1.0) {
        MeshReadOptions read;
        read.unitToMm = unitToMm;
        auto s = readScene(model, read);
        if (!s) return s.error();
        return scene(*s, model.string(), file, style, caption, section);
    }
};

} // namespace

Result<void> runScanChain(const fs::path& stage, const ScanChainInput& input, const master::MasterSettings& masterSettings, const Settings& settings,
                          PictureRenderer* renderer, const Callbacks& callbacks, Steps& steps, ProcessResult& result,
                          std::vector<report::Picture>& picturesOut) {
    const bool pictures = settings.pictureSize > 0;
    if (pictures && !renderer) return makeError("vitrine process: pictures asked for without a renderer (internal)");
    std::error_code ec;
    fs::create_directories(stage / "pictures", ec);
    if (ec) return makeError(stage.string() + ": cannot create the staging folder: " + ec.message());

    steps.next("master model");
    auto master = master::buildMaster(input.scan, masterSettings, callbacks.progress);
    if (!master) return master.error();
    package::TexturedLodSettings bakeSettings = settings.bake;
    // The colour source, before the master is written: it recolours the master's vertices too. A textured
    // scan colours them and every level's diffuse map from its own texture (package/scan_colour.h); photos
    // from the projection (texture/projective.h).
    if (auto t = package::useScanTexture(input.scan, masterSettings, *master, &bakeSettings.bake); !t) return t.error();
    std::string textureSection;
    if (input.colourFor) {
        auto colour = input.colourFor(*master, &textureSection);
        if (!colour) return colour.error();
        bakeSettings.bake.colour = *colour;
    }
    for (const auto& w : master->warnings) warn(callbacks, w);
    if (auto w = master::writeMasterPackage(stage, *master, masterSettings); !w) return w.error();
    // writeMasterPackage writes report.json whole: the earlier stages' sections go in after it.
    for (const auto& [name, json] : input.sections)
        if (auto w = package::mergeReportSection(stage, name, json); !w) return w.error();
    if (!input.source.empty())
        if (auto w = package::mergeReportSection(stage, "source", jsonString(input.source)); !w) return w.error();
    if (!textureSection.empty())
        if (auto w = package::mergeReportSection(stage, "texture", textureSection); !w) return w.error();
    if (master->remeshed && !master->remesh.boundMet)
        failCheck(result, format("master: the remesh's distance bound (%.4g mm) was not met", master->remesh.maxDistance));
    std::optional<double> masterDeviationRange;
    if (master->remeshed) { // without a remesh the master is the repaired scan itself
        auto r = writeMasterDeviation(stage, *master);
        if (!r) return r.error();
        masterDeviationRange = *r;
    }

    steps.next("derived models");
    const auto masterGlb = stage / "master.glb";
    auto derived = derive::deriveModels(masterGlb, stage, settings.derive, callbacks.progress);
    if (!derived) return derived.error();
    if (auto w = derive::writeDerivedPackage(stage, *derived, settings.derive); !w) return w.error();
    for (const auto& l : derived->lods)
        if (!l.decimate.reachedBudget) failCheck(result, l.spec.name + ": the triangle budget was not reached");

    // Pictures of the untextured models come before the bake replaces derived/<lod>.glb.
    std::vector<report::Picture> pictureList = input.pictures;
    Shooter shoot{renderer, stage, {}, &pictureList};
    std::optional<ImageData> masterPicture, lowPlain;
    std::string evidenceReference = "pictures/master.png"; // what the derived models' pictures are compared with
    // The evidence is shown on the lightest level.
    const std::string evidenceLod =
        std::min_element(derived->lods.begin(), derived->lods.end(), [](const auto& x, const auto& y) { return x.mesh.faces.size() < y.mesh.faces.size(); })
            ->spec.name;
    if (pictures) {
        steps.next("pictures of the scan, the master and the derived models");
        asset::Bounds b;
        for (const auto& p : master->master.positions) b.extend(glm::vec3(p));
        shoot.camera = pictureCameraFor(b, settings.pictureSize, renderer->orbitFovDeg());
        if (auto r = shoot.model(input.scan, "scan.png", PictureStyle::Shaded, "the scan as read (" + std::to_string(master->readFaces) + " faces)",
                                 "Scan and master", input.scanUnitToMm);
            !r)
            return r.error();
        auto m = shoot.model(masterGlb, "master.png", PictureStyle::Shaded, "master model (" + std::to_string(master->master.faces.size()) + " faces)",
                             "Scan and master");
        if (!m) return m.error();
        masterPicture = std::move(*m);
        // A textured scan: the evidence's reference is the scan with its texture, not the master, whose vertex
        // colours cannot hold it (package/scan_colour.h).
        auto reference = package::texturedScanReference(input.scan, masterSettings, *master);
        if (!reference) return reference.error();
        if (*reference) {
            auto r = shoot.scene(**reference, input.scan.string(), "scan_textured.png", PictureStyle::Shaded,
                                 "the scan with its texture, in the master's frame and material (the evidence's reference)", "Scan and master");
            if (!r) return r.error();
            evidenceReference = "pictures/scan_textured.png";
            masterPicture = std::move(*r);
        }
        if (masterDeviationRange) {
            const std::string caption = format("the master's signed deviation from the scan, blue -%.3g mm, white 0, red +%.3g mm (the bound)",
                                               *masterDeviationRange, *masterDeviationRange);
            if (auto r = shoot.model(stage / "master_deviation.glb", "master_deviation.png", PictureStyle::Colours, caption, "Scan and master"); !r)
                return r.error();
            pictureList.back().scaleMm = *masterDeviationRange;
        }
        for (const auto& l : derived->lods) {
            const auto lod = stage / "derived" / (l.spec.name + ".glb");
            auto plain = shoot.model(lod, l.spec.name + "_nomaps.png", PictureStyle::Shaded,
                                     l.spec.name + " (" + std::to_string(l.mesh.faces.size()) + " triangles) without maps", "Derived models");
            if (!plain) return plain.error();
            if (l.spec.name == evidenceLod) lowPlain = std::move(*plain);
            const std::string caption = format("%s: signed deviation from the master, blue -%.3g mm, white 0, red +%.3g mm", l.spec.name.c_str(),
                                               l.colourRangeMm, l.colourRangeMm);
            if (auto r = shoot.model(stage / "derived" / (l.spec.name + "_deviation.glb"), l.spec.name + "_deviation.png", PictureStyle::Colours,
                                     caption, "Derived models");
                !r)
                return r.error();
            pictureList.back().scaleMm = l.colourRangeMm;
        }
    }

    steps.next("UV atlas and baked maps");
    bakeSettings.masterTriangles = master->master.faces.size();
    // Auto is decided on the master (uv::choosePartition): once here, not again for every level.
    if (bakeSettings.atlas.partition == uv::Partition::Auto)
        bakeSettings.atlas.partition = uv::choosePartition(master->master, bakeSettings.atlas.featureAngleDeg);
    std::vector<package::TexturedLodResult> baked;
    for (const auto& l : derived->lods) {
        auto r = package::bakeTexturedLod(master->master, l.mesh, l.spec.name, stage, bakeSettings, callbacks.progress);
        if (!r) return r.error();
        baked.push_back(std::move(*r));
    }
    if (auto w = package::mergeBakeSection(stage, baked, bakeSettings); !w) return w.error();

    std::optional<EvidenceFigures> evidence;
    if (pictures) {
        steps.next("pictures of the textured models and the evidence");
        std::optional<ImageData> lowMaps;
        for (const auto& l : derived->lods) {
            const auto glb = stage / "derived" / (l.spec.name + ".glb");
            if (auto image = shoot.model(glb, l.spec.name + "_maps.png", PictureStyle::Shaded, l.spec.name + " with its baked maps", "Textured models");
                !image)
                return image.error();
            // Gloss and occlusion are stored once, in the ORM map (bake/orm.h), so the page shows that one.
            for (const auto& [map, caption] : {std::pair{"diffuse", "diffuse"}, std::pair{"normal", "normal"}, std::pair{"height", "height"},
                                               std::pair{"orm", "occlusion (R) and roughness = 1 - gloss (G)"}})
                pictureList.push_back({"textures/" + l.spec.name + "_" + map + ".png", l.spec.name + " " + caption + " map (level 0)", "Maps"});
            if (l.spec.name != evidenceLod) continue;
            // The evidence render leaves the occlusion map out: the renderer computes no ambient occlusion for the
            // master it is compared with, so the baked occlusion would count as a difference although it is the
            // master's own. Every other map is used.
            auto scene = readScene(glb);
            if (!scene) return scene.error();
            for (auto& m : scene->materials) m.occlusionTexture = {};
            auto image = shoot.scene(*scene, glb.string(), l.spec.name + "_maps_evidence.png", PictureStyle::Shaded,
                                     l.spec.name + " with its maps but no occlusion map (the evidence render)", "Textured models");
            if (!image) return image.error();
            lowMaps = std::move(*image);
        }
        auto e = compareEvidence(*masterPicture, *lowPlain, *lowMaps);
        if (!e) return e.error();
        if (e->hurt) failCheck(result, "evidence: the maps make " + evidenceLod + " look worse than without them (check the bake)");
        if (auto w = package::mergeReportSection(stage, "evidence", evidenceJson(evidenceLod, shoot.camera, *e, evidenceReference)); !w) return w.error();
        result.lines.push_back(format("evidence (%s vs %s): without maps PSNR %.2f dB, mean dE00 %.3f; with maps PSNR %.2f dB, mean dE00 %.3f%s",
                                      evidenceLod.c_str(), evidenceReference == "pictures/master.png" ? "master" : "the textured scan", e->without.psnrDb, e->without.meanDeltaE00, e->with.psnrDb, e->with.meanDeltaE00,
                                      e->hurt ? "  (the maps make it WORSE: check the bake)"
                                      : e->closer ? ""
                                                  : "  (no gain: the low-poly model already matches)"));
        evidence = *e;
        if (input.heldOut) {
            auto section = input.heldOut(stage, stage / "derived" / (evidenceLod + ".glb"), *renderer, pictureList, result);
            if (!section) return section.error();
            if (!section->empty())
                if (auto w = package::mergeReportSection(stage, "held_out", *section); !w) return w.error();
        }
    }

    result.lines.push_back(format("master: %zu -> %zu faces, scan -> master max %.4f mm, master -> scan max %.4f mm", master->readFaces,
                                  master->master.faces.size(), master->inputToMaster.max, master->masterToInput.max));
    const master::Box box = master::bounds(master->master);
    result.lines.push_back(format("master size: %.2f x %.2f x %.2f mm (bounding box), diagonal %.2f mm", box.size().x, box.size().y, box.size().z,
                                  box.diagonal()));
    for (size_t i = 0; i < derived->lods.size(); ++i) {
        const auto& l = derived->lods[i];
        const auto& b = baked[i];
        result.lines.push_back(format("%-5s %7zu triangles, RMS %.4f mm, Hausdorff %.4f mm; maps %d px, %zu charts, fill %.1f %%, %zu misses",
                                      l.spec.name.c_str(), l.mesh.faces.size(), l.deviation.rms, l.deviation.hausdorff, b.atlas.textureSize,
                                      size_t(b.atlas.charts), 100.0 * b.atlas.fillRate, size_t(b.bake.misses)));
    }
    // report.html is written by the caller, once its own sections are in.
    picturesOut = std::move(pictureList);
    return {};
}

} // namespace vitrine::pipeline::process::detail
