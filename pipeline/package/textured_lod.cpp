// The bake stage: atlas -> maps -> textured glb (textured_lod.h).
#include "vitrine/pipeline/package/textured_lod.h"

#include "vitrine/atomic_file.h"
#include "vitrine/gltf_writer.h"
#include "vitrine/pipeline/bake/orm.h"
#include "vitrine/tangents.h"

#include <nlohmann/json.hpp>

#include <chrono>

namespace vitrine::pipeline::package {
namespace {

using nlohmann::json;

int addTexture(asset::Scene& scene, ImageData level0) {
    scene.images.push_back(std::move(level0));
    scene.textures.push_back({int(scene.images.size()) - 1, 0});
    return int(scene.textures.size()) - 1;
}

} // namespace

Result<TexturedLodResult> bakeTexturedLod(const master::TriMesh& master, const master::TriMesh& lod, const std::string& name,
                                          const std::filesystem::path& dir, const TexturedLodSettings& s, const ProgressFn& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    TexturedLodResult r;
    r.name = name;
    uv::AtlasSettings as = s.atlas;
    as.masterTriangles = s.masterTriangles ? s.masterTriangles : master.faces.size();
    if (as.partition == uv::Partition::Auto) as.partition = uv::choosePartition(master, as.featureAngleDeg); // atlas.h: the object's kind
    if (s.size > 0) as.size = s.size;
    if (progress) progress("atlas " + name, 0.0);
    auto atlas = uv::buildAtlas(lod, as, progress);
    if (!atlas) return makeError("bake " + name + ": UV atlas: " + atlas.message());
    r.atlas = atlas->report;
    asset::Primitive prim = std::move(atlas->primitive);
    // MikkTSpace frames, with vertices split where corners disagree (mirrored UVs), BEFORE baking: the baker
    // uses a primitive's own tangents, so the maps are baked in exactly the frames the glb carries.
    generateTangentsSplitting(prim);

    bake::BakeSettings bs = s.bake;
    bs.size = atlas->report.textureSize;
    auto maps = bake::bakeMaps(master, prim, bs, progress);
    if (!maps) return makeError("bake " + name + ": " + maps.message());
    r.bake = maps->report;
    r.heightScaleMm = maps->heightScaleMm;
    r.heightOffsetMm = maps->heightOffsetMm;
    if (auto w = bake::writeMaps(dir, name, *maps); !w) return w.error();
    for (const char* map : {"diffuse", "normal", "height", "orm"})
        for (const char* ext : {".png", ".ktx2"}) r.files.push_back("textures/" + name + "_" + map + ext);

    // The textured model, with the tangents written so that every glTF viewer uses the baker's frame
    // (glTF 2.0 §3.7.2.1).
    prim.material = 0;
    prim.colors.clear(); // the diffuse map carries them now; COLOR_0 would multiply them in a second time (glTF 2.0 §3.9.2)
    r.triangles = prim.triangleCount();
    r.vertices = prim.positions.size();
    asset::Scene scene = asset::sceneFromPrimitive(std::move(prim), name, "");
    // Trilinear, clamped: an atlas has no wrap-around, and its padding, not the opposite edge, is what a
    // border texel's filter footprint should reach.
    asset::Sampler sampler;
    sampler.wrapS = sampler.wrapT = asset::Wrap::ClampToEdge;
    scene.samplers.push_back(sampler);
    asset::Material m;
    m.name = name + " (baked from the master)";
    m.metallicFactor = 0.0f;
    m.roughnessFactor = 1.0f; // the ORM texture carries roughness
    m.baseColorTexture.texture = addTexture(scene, maps->diffuse.front());
    m.normalTexture.texture = addTexture(scene, maps->normal.front());
    // One texture for both (glTF 2.0 §3.9.2, §3.9.3): writeMaps stored gloss and occlusion only in the ORM map.
    const int ormTexture = addTexture(scene, bake::ormLevel(maps->gloss.front(), maps->occlusion.front()));
    m.metallicRoughnessTexture.texture = ormTexture;
    m.occlusionTexture.texture = ormTexture;
    m.heightTexture.texture = addTexture(scene, maps->height.front());
    m.heightScaleMm = float(maps->heightScaleMm);
    m.heightOffsetMm = float(maps->heightOffsetMm);
    scene.materials.push_back(m);
    GltfWriteOptions wo;
    for (const char* map : {"diffuse", "normal", "orm", "height"}) wo.imageKtx2Uris.push_back("../textures/" + name + "_" + map + ".ktx2");
    const auto glb = dir / "derived" / (name + ".glb");
    std::error_code ec;
    std::filesystem::create_directories(glb.parent_path(), ec);
    if (auto w = writeGlb(glb, scene, wo); !w) return w.error();
    r.files.push_back("derived/" + name + ".glb");
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (progress) progress("bake " + name, 1.0);
    return r;
}

std::string bakeReportJson(const std::vector<TexturedLodResult>& lods, const TexturedLodSettings& s) {
    json j;
    j["settings"] = {{"size", s.size > 0 ? json(s.size) : json("auto")},
                     {"supersample", s.bake.supersample},
                     {"max_distance_relative", s.bake.maxDistanceRel},
                     {"dilate_px", s.bake.dilatePx},
                     {"material_class", s.bake.material.name},
                     {"base_glossiness", s.bake.material.glossiness},
                     {"normal_bits", s.bake.normalBits},
                     {"occlusion_rays", s.bake.occlusionRays},
                     {"padding_px", s.atlas.paddingPx}};
    json arr = json::array();
    for (const auto& l : lods) {
        const auto& a = l.atlas;
        const auto& b = l.bake;
        arr.push_back({{"name", l.name},
                       {"file", "derived/" + l.name + ".glb"},
                       {"triangles", l.triangles},
                       {"vertices", l.vertices},
                       {"atlas",
                        {{"partition", uv::partitionName(a.partition)},
                         {"charts", a.charts},
                         {"texture_size", a.textureSize},
                         {"padding_px", a.paddingPx},
                         {"fill_rate", a.fillRate},
                         {"texel_size_mm", a.texelSizeMm},
                         {"stretch_l2", a.stretchL2},
                         {"stretch_linf", a.stretchLinf},
                         {"area_distortion_max", a.areaDistortionMax},
                         {"area_distortion_mean", a.areaDistortionMean},
                         {"angle_distortion_mean_deg", a.angleDistortionMeanDeg},
                         {"angle_distortion_max_deg", a.angleDistortionMaxDeg},
                         {"sharp_edge_fraction", a.sharpEdgeFraction},
                         {"flat_edge_fraction", a.flatEdgeFraction},
                         {"splits", {{"topology", a.splitsTopology}, {"flip", a.splitsFlip}, {"stretch", a.splitsStretch}}},
                         {"size_rule_master_triangles", a.masterTriangles},
                         {"size_rule_met", a.sizeRuleMet},
                         {"seconds", a.seconds}}},
                       {"bake",
                        {{"size", b.size},
                         {"supersample", b.supersample},
                         {"samples", b.samples},
                         {"misses", b.misses},
                         {"ambiguous", b.ambiguous},
                         {"back_facing", b.backFacing},
                         {"uv_overlaps", b.uvOverlaps},
                         {"max_distance_mm", b.maxDistanceMm},
                         {"max_abs_height_mm", b.maxAbsHeightMm},
                         {"covered_fraction", b.coveredFraction},
                         {"seconds", b.seconds}}},
                       {"height_scale_mm", l.heightScaleMm},
                       {"height_offset_mm", l.heightOffsetMm},
                       {"files", l.files},
                       {"seconds", l.seconds}});
    }
    j["lods"] = arr;
    return j.dump(2);
}

Result<void> mergeReportSection(const std::filesystem::path& dir, const std::string& section, const std::string& text) {
    const json value = json::parse(text, nullptr, false);
    if (value.is_discarded()) return makeError("report section '" + section + "' is not valid JSON");
    const auto path = dir / "report.json";
    json report = json::object();
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) {
        auto bytes = readFile(path, size_t(64) << 20);
        if (!bytes) return bytes.error();
        report = json::parse(bytes->begin(), bytes->end(), nullptr, false);
        if (report.is_discarded() || !report.is_object()) return makeError(path.string() + ": exists but is not a JSON object; not overwritten");
    }
    report[section] = value;
    return writeFileAtomically(path, std::string_view(report.dump(2) + "\n"));
}

Result<void> mergeBakeSection(const std::filesystem::path& dir, const std::vector<TexturedLodResult>& lods,
                              const TexturedLodSettings& settings) {
    json section = json::parse(bakeReportJson(lods, settings));
    const auto path = dir / "report.json";
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) {
        auto bytes = readFile(path, size_t(64) << 20);
        if (!bytes) return bytes.error();
        const json report = json::parse(bytes->begin(), bytes->end(), nullptr, false);
        if (report.is_object() && report.contains("bake") && report["bake"].contains("lods") && report["bake"]["lods"].is_array()) {
            json merged = json::array();
            for (const json& old : report["bake"]["lods"]) {
                bool replaced = false;
                for (const auto& l : lods) replaced |= old.contains("name") && old["name"] == l.name;
                if (!replaced) merged.push_back(old);
            }
            for (const json& l : section["lods"]) merged.push_back(l);
            section["lods"] = merged;
        }
    }
    return mergeReportSection(dir, "bake", section.dump(2));
}

} // namespace vitrine::pipeline::package
