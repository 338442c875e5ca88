// A textured scan's texture as the package's colour source (package/scan_colour.h).
#include "vitrine/pipeline/package/scan_colour.h"

#include "vitrine/atomic_file.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace vitrine::pipeline::package {
namespace {

using json = nlohmann::json;

// Below this fraction of the master's vertex samples finding the scan within its search distance, the
// texture is not the master's (a wrong --scan, or a transform that does not match): refused, not baked.
constexpr double kMinCoverage = 0.9;

// A texture that does not cover the master is refused.
Result<void> checkCoverage(const bake::ScanTexture& texture, const master::TriMesh& mesh) {
    const double covered = texture.coverage(mesh);
    if (covered < kMinCoverage) {
        char b[200];
        std::snprintf(b, sizeof b, ": its surface is within %.3g mm of only %.1f %% of the master's vertices: it is not the scan this master was made from",
                      texture.searchDistanceMm(), 100.0 * covered);
        return makeError(texture.sourcePath() + b);
    }
    return {};
}

// The master stage's similarity as report.json writes it (master.cpp, similarityJson: rotation row by row).
Result<master::Similarity> similarityFrom(const json& t, const std::string& file) {
    auto bad = [&] { return makeError(file + ": scale.total_transform is not {scale, rotation 3x3, translation_mm}"); };
    if (!t.is_object() || !t.contains("scale") || !t.contains("rotation") || !t.contains("translation_mm")) return bad();
    const json &s = t["scale"], &r = t["rotation"], &x = t["translation_mm"];
    if (!s.is_number() || !r.is_array() || r.size() != 3 || !x.is_array() || x.size() != 3) return bad();
    master::Similarity out;
    out.scale = s.get<double>();
    for (int row = 0; row < 3; ++row) {
        if (!r[size_t(row)].is_array() || r[size_t(row)].size() != 3) return bad();
        for (int col = 0; col < 3; ++col) {
            if (!r[size_t(row)][size_t(col)].is_number()) return bad();
            out.rotation[col][row] = r[size_t(row)][size_t(col)].get<double>();
        }
        if (!x[size_t(row)].is_number()) return bad();
        out.translation[row] = x[size_t(row)].get<double>();
    }
    return out;
}

} // namespace

Result<std::shared_ptr<const bake::ScanTexture>> useScanTexture(const std::filesystem::path& scan, const master::MasterSettings& settings,
                                                                master::MasterResult& m, bake::BakeSettings* bake) {
    if (!m.scanTextured) return std::shared_ptr<const bake::ScanTexture>(); // no second reading of an untextured scan
    auto texture = bake::ScanTexture::read(scan, settings.read, m.scale.total);
    if (!texture) return texture.error();
    if (!*texture) return *texture;
    if (auto r = checkCoverage(**texture, m.master); !r) return r.error();
    (*texture)->colourVertices(m.master);
    m.colourSource = "the scan's base colour texture, averaged over each master vertex's dual cell; " + (*texture)->describe();
    if (bake) bake->colour = *texture;
    return *texture;
}

Result<std::shared_ptr<const bake::ScanTexture>> scanTextureForMaster(const std::filesystem::path& masterFile, const master::TriMesh& masterMesh,
                                                                      const std::filesystem::path& scan, const MeshReadOptions& read,
                                                                      std::string* note) {
    auto say = [&](const std::string& s) { if (note) *note = s; };
    const std::filesystem::path reportPath = masterFile.parent_path() / "report.json";
    std::filesystem::path source = scan;
    MeshReadOptions options = read;
    master::Similarity toMaster;
    std::error_code ec;
    if (std::filesystem::is_regular_file(reportPath, ec)) {
        auto bytes = readFile(reportPath, size_t(64) << 20);
        if (!bytes) return bytes.error();
        const json report = json::parse(bytes->begin(), bytes->end(), nullptr, false);
        if (report.is_discarded() || !report.is_object()) return makeError(reportPath.string() + ": not a JSON object");
        if (report.contains("scale") && report["scale"].contains("total_transform")) {
            auto t = similarityFrom(report["scale"]["total_transform"], reportPath.string());
            if (!t) return t.error();
            toMaster = *t;
        }
        if (report.contains("unit_to_mm") && report["unit_to_mm"].is_number()) options.unitToMm = report["unit_to_mm"].get<double>();
        if (source.empty() && report.contains("source") && report["source"].is_string()) source = report["source"].get<std::string>();
    } else if (source.empty()) {
        say("no " + reportPath.string() + " names the master's scan: diffuse from the master's vertex colours");
        return std::shared_ptr<const bake::ScanTexture>();
    }
    if (source.empty() || (scan.empty() && !std::filesystem::is_regular_file(source, ec))) {
        say(reportPath.string() + (source.empty() ? " names no scan" : " names the scan " + source.string() + ", which is not here") +
            ": diffuse from the master's vertex colours (--scan FILE names it)");
        return std::shared_ptr<const bake::ScanTexture>();
    }
    auto texture = bake::ScanTexture::read(source, options, toMaster);
    if (!texture) return texture.error();
    if (!*texture) {
        say(source.string() + " has no base colour texture: diffuse from the master's vertex colours");
        return *texture;
    }
    // The master's own colours were made by the master stage; here the texture must only cover it.
    if (auto r = checkCoverage(**texture, masterMesh); !r) return r.error();
    say("diffuse from " + (*texture)->describe());
    return *texture;
}

Result<std::optional<asset::Scene>> texturedScanReference(const std::filesystem::path& scan, const master::MasterSettings& settings,
                                                          const master::MasterResult& m) {
    if (!m.scanTextured) return std::optional<asset::Scene>();
    auto scene = readScene(scan, settings.read);
    if (!scene) return scene.error();
    for (asset::Material& mat : scene->materials) {
        asset::Material ref = master::scanMaterial(mat.name, true);
        const bool specGloss = mat.workflow == asset::Workflow::SpecularGlossiness;
        ref.baseColorFactor = master::baseColourFactor(mat);
        ref.baseColorTexture = specGloss ? mat.diffuseTexture : mat.baseColorTexture;
        ref.doubleSided = mat.doubleSided;
        mat = ref;
    }
    // The similarity as a node matrix (column-major: the columns of s R, then the translation).
    const master::Similarity& t = m.scale.total;
    asset::Node root;
    root.name = "master frame";
    glm::dmat4 local(t.scale * t.rotation);
    local[3] = glm::dvec4(t.translation, 1.0);
    root.local = glm::mat4(local);
    root.children = scene->roots;
    scene->nodes.push_back(root);
    scene->roots = {int(scene->nodes.size() - 1)};
    return std::optional<asset::Scene>(std::move(*scene));
}

} // namespace vitrine::pipeline::package
