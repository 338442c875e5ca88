// `vitrine bake MASTER DERIVED --out DIR [--size auto|N]`: the bake stage alone (pipeline/package/textured_lod.h).
#include "args.h"
#include "command.h"

#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/package/scan_colour.h"
#include "vitrine/pipeline/package/textured_lod.h"

#include <cstdio>

namespace vitrine::app {
namespace {

constexpr std::string_view kUsage = R"(usage: vitrine bake MASTER DERIVED --out DIR [options]

Carries the master's detail into a derived model's maps: UV atlas (charts, LSCM, packing) and hardened
normals, then rays from the derived surface to the master (Embree) for the diffuse, tangent-space
normal, height, gloss and occlusion maps, baked at twice the size and filtered down, dilated, with
mip chains made here (diffuse in linear light, normals renormalised with their lost variance in the
gloss). Writes DIR/textures/NAME_{diffuse,normal,height,orm}.{png,ktx2} (level 0 as PNG, the chain
as Zstandard KTX2; gloss and occlusion packed into orm, the material's metallic-roughness and
occlusion texture) and the textured DIR/derived/NAME.glb (NAME = DERIVED's file stem), and a "bake" section in DIR/report.json.

  --out DIR             the package folder (usually the master's)
  --size auto|N         texture side (default auto: the smallest 2^n, n in [8, 13], with
                        A_n <= 2^(2n)/100 F_r, A_n = the master's triangles, F_r the atlas fill rate)
  --units mm|cm|m|in    unit of PLY/OBJ/STL inputs (default mm; glTF is always metres)
  --max-distance REL    ray search distance, fraction of the master's diagonal (default 0.02)
  --normal-bits 8|16    normal map precision (default 8)
  --scan auto|none|FILE the diffuse map's source (default auto: the scan named by the report.json beside
                        MASTER, when it has a base colour texture, in the master's frame by that report's
                        scale.total_transform; none: the master's vertex colours; FILE: that textured scan,
                        with the report's transform and units when there is one)

Exit codes: 0 written, 1 written but more than 0.5 % of the rays found no master surface, 2 bad arguments or input.
)";

Result<pipeline::master::TriMesh> readMesh(const std::string& path, const MeshReadOptions& read) {
    auto scene = readScene(path, read);
    if (!scene) return scene.error();
    auto mesh = pipeline::master::meshFromScene(*scene);
    if (!mesh) return makeError(path + ": " + mesh.message());
    // A glb splits vertices along creases and seams; the atlas and the baker need the connected surface.
    pipeline::master::weldExactDuplicates(*mesh);
    return mesh;
}

int run(std::span<const std::string> args) {
    const std::vector<OptionSpec> spec{{"--out"}, {"--size"}, {"--units"}, {"--max-distance"}, {"--normal-bits"}, {"--scan"}};
    auto parsed = parseArgs(args, spec);
    auto fail = [](const std::string& m) {
        std::fprintf(stderr, "vitrine bake: %s\n", m.c_str());
        return kExitUsage;
    };
    if (!parsed) return fail(parsed.message());
    if (parsed->positional.size() != 2) return fail("expected MASTER and DERIVED (see vitrine bake --help)");
    auto out = parsed->get("--out");
    if (!out) return fail("--out DIR is required");
    pipeline::package::TexturedLodSettings s;
    if (auto v = parsed->get("--size"); v && *v != "auto") {
        auto n = parseInt(*v, "--size");
        if (!n) return fail(n.message());
        if (*n < 16 || *n > 16384 || (*n & (*n - 1)) != 0) return fail("--size must be auto or a power of two in [16, 16384]");
        s.size = *n;
    }
    MeshReadOptions read;
    if (auto u = parsed->get("--units")) {
        auto f = unitToMm(*u);
        if (!f) return fail(f.message());
        read.unitToMm = *f;
    }
    if (auto v = parsed->get("--max-distance")) {
        auto x = parseNumber(*v, "--max-distance");
        if (!x) return fail(x.message());
        if (!(*x > 0 && *x <= 1)) return fail("--max-distance must be in (0, 1] (a fraction of the master's diagonal)");
        s.bake.maxDistanceRel = *x;
    }
    if (auto v = parsed->get("--normal-bits")) {
        if (*v != "8" && *v != "16") return fail("--normal-bits must be 8 or 16");
        s.bake.normalBits = *v == "8" ? 8 : 16;
    }
    // The maps are added to a package (or a new folder): never to a folder Vitrine did not make.
    const std::filesystem::path inputs[] = {parsed->positional[0], parsed->positional[1]};
    const std::string owned[] = {"derived/", "textures/", "report.json"};
    auto folder = pipeline::package::OutputFolder::open(*out, pipeline::package::OutputMode::Add, inputs, owned, "vitrine bake");
    if (!folder) return fail(folder.message());
    auto master = readMesh(parsed->positional[0], read);
    if (!master) return fail(master.message());
    auto lod = readMesh(parsed->positional[1], read);
    if (!lod) return fail(lod.message());
    // A textured scan is the diffuse map's source (package/scan_colour.h, docs/bake.md).
    if (const std::string scan = parsed->get("--scan").value_or("auto"); scan != "none") {
        std::string note;
        auto texture = pipeline::package::scanTextureForMaster(parsed->positional[0], *master, scan == "auto" ? "" : scan, read, &note);
        if (!texture) return fail(texture.message());
        if (scan != "auto" && !*texture) return fail(scan + ": has no base colour texture to bake the diffuse map from");
        std::fprintf(stderr, "vitrine bake: %s\n", note.c_str());
        s.bake.colour = *texture;
    }
    const std::string name = std::filesystem::path(parsed->positional[1]).stem().string();
    auto r = pipeline::package::bakeTexturedLod(*master, *lod, name, *out, s, pipeline::stderrProgress());
    if (!r) return fail(r.message());
    if (auto w = pipeline::package::mergeBakeSection(*out, {*r}, s); !w) return fail(w.message());
    if (auto p = folder->publish(); !p) return fail(p.message());
    std::printf("%s: %zu triangles, %zu charts, %d px (fill %.1f %%, texel %.3f mm), %zu samples, %zu misses, %zu ambiguous, "
                "height %.4f..%.4f mm, %.1f s\n",
                name.c_str(), r->triangles, size_t(r->atlas.charts), r->atlas.textureSize, 100.0 * r->atlas.fillRate, r->atlas.texelSizeMm,
                size_t(r->bake.samples), size_t(r->bake.misses), size_t(r->bake.ambiguous), r->heightOffsetMm,
                r->heightOffsetMm + r->heightScaleMm, r->seconds);
    // A few misses are normal where the scan has holes; more than 0.5 % of the rays means Δmax or the
    // derived model is off.
    return double(r->bake.misses) <= 0.005 * double(r->bake.samples) ? kExitOk : kExitCheckFailed;
}

const Registrar kRegistrar{{"bake", "UV atlas and baked maps (diffuse, normal, height, gloss, occlusion) from master to a derived model", kUsage, run}};

} // namespace
} // namespace vitrine::app
