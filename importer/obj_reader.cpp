// Wavefront OBJ + MTL reader (the "Advanced Visualizer" appendix B1/B2 formats as commonly written by
// photogrammetry tools: MeshLab, RealityCapture, Metashape). One primitive per material used.
#include "confine.h"
#include "vitrine/atomic_file.h"
#include "vitrine/colour.h"
#include "vitrine/mesh_readers.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <string_view>
#include <unordered_map>

namespace vitrine {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The line starting at `pos` (without its '\n'); advances `pos` past it.
std::string_view nextLine(std::string_view text, size_t& pos) {
    size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    const std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    return line;
}

struct Cursor {
    std::string_view s;
    size_t i = 0;
    void skip() { while (i < s.size() && isSpace(s[i])) ++i; }
    std::string_view word() {
        skip();
        const size_t b = i;
        while (i < s.size() && !isSpace(s[i])) ++i;
        return s.substr(b, i - b);
    }
    std::string_view rest() {
        skip();
        size_t e = s.size();
        while (e > i && isSpace(s[e - 1])) --e;
        return s.substr(i, e - i);
    }
    bool number(double& out) {
        const std::string_view w = word();
        if (w.empty()) return false;
        const char* b = w.data();
        if (*b == '+') ++b;
        auto [p, ec] = std::from_chars(b, w.data() + w.size(), out);
        return ec == std::errc() && p == w.data() + w.size();
    }
};

struct CornerKey {
    std::uint32_t v, t, n;
    bool operator==(const CornerKey& o) const { return v == o.v && t == o.t && n == o.n; }
};
struct CornerKeyHash {
    size_t operator()(const CornerKey& k) const {
        std::uint64_t h = k.v * 0x9E3779B97F4A7C15ull;
        h ^= (std::uint64_t(k.t) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2));
        h ^= (std::uint64_t(k.n) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2));
        return size_t(h);
    }
};

struct Builder {
    asset::Primitive prim;
    std::unordered_map<CornerKey, std::uint32_t, CornerKeyHash> ids;
};

struct MtlResult {
    std::map<std::string, int> byName;
    // Each MTL file is read, and each texture decoded, once however often it is named: a few bytes of
    // "mtllib big.mtl" or "map_Kd big.png" lines must not decode the same image again and again.
    std::set<std::filesystem::path> mtlRead;
    std::map<std::filesystem::path, int> textureByPath;
};

// A file named by the OBJ or its MTL, relative to `folder` (backslashes taken as '/', as Windows tools write
// them), confined to `root`, the OBJ's canonical folder (confine.h: the glTF reader's rule for URIs).
Result<std::filesystem::path> confined(const std::filesystem::path& root, const std::filesystem::path& folder, std::string name,
                                       const std::string& what) {
    std::replace(name.begin(), name.end(), '\\', '/');
    const std::filesystem::path p = folder / name;
    if (!detail::insideFolder(root, p)) return makeError(what + " '" + name + "' leaves the OBJ's folder " + root.string());
    return p;
}

bool isFile(const std::filesystem::path& p) {
    std::error_code ec;
    return std::filesystem::is_regular_file(p, ec);
}

// map_Kd's options (Wavefront MTL, "Options for texture map statements") and how many values each
// takes; -o, -s and -t take one to three numbers. What follows the options is the file name, spaces
// and all.
std::string textureFileName(std::string_view rest) {
    static const std::map<std::string_view, int> kArgs = {{"-blendu", 1}, {"-blendv", 1}, {"-bm", 1}, {"-boost", 1},
                                                          {"-cc", 1},     {"-clamp", 1},  {"-imfchan", 1}, {"-mm", 2},
                                                          {"-texres", 1}, {"-type", 1},   {"-o", -3},  {"-s", -3}, {"-t", -3}};
    Cursor c{rest};
    for (;;) {
        const size_t at = c.i;
        const std::string_view w = c.word();
        auto it = kArgs.find(w);
        if (w.empty() || it == kArgs.end()) {
            c.i = at;
            break;
        }
        if (it->second > 0) {
            for (int k = 0; k < it->second; ++k) c.word();
        } else { // up to three numbers
            for (int k = 0; k < -it->second; ++k) {
                const size_t before = c.i;
                double v;
                if (!c.number(v)) {
                    c.i = before;
                    break;
                }
            }
        }
    }
    return std::string(c.rest());
}

// Parses one .mtl file into scene materials (metal-rough; Ns is mapped to roughness as
// r = sqrt(2 / (Ns + 2)), the Blinn-Phong <-> Beckmann/GGX correspondence of Walter et al. 2007 §5.2).
Result<void> readMtl(const std::filesystem::path& path, const std::filesystem::path& root, asset::Scene& scene, MtlResult& out,
                     const MeshReadOptions& options) {
    auto data = readFile(path, size_t(64) << 20);
    if (!data) return data.error();
    const std::string_view text(data->data(), data->size());
    asset::Material* m = nullptr;
    size_t pos = 0, lineNo = 0;
    while (pos < text.size()) {
        Cursor c{nextLine(text, pos)};
        ++lineNo;
        const std::string_view k = c.word();
        if (k.empty() || k[0] == '#') continue;
        auto bad = [&](const std::string& what) { return makeError(path.string() + " line " + std::to_string(lineNo) + ": " + what); };
        if (k == "newmtl") {
            asset::Material mat;
            mat.name = std::string(c.rest());
            mat.metallicFactor = 0.0f; // OBJ materials are dielectric unless Pm says otherwise
            mat.roughnessFactor = 1.0f;
            out.byName[mat.name] = int(scene.materials.size());
            scene.materials.push_back(mat);
            m = &scene.materials.back();
            continue;
        }
        if (!m) continue; // statements before the first newmtl belong to nothing
        double v[3];
        if (k == "Kd") {
            for (auto& x : v) if (!c.number(x) || !std::isfinite(x)) return bad("Kd needs three numbers");
            m->baseColorFactor = glm::vec4(float(v[0]), float(v[1]), float(v[2]), m->baseColorFactor.a);
        } else if (k == "d" || k == "Tr") {
            if (!c.number(v[0]) || !std::isfinite(v[0])) return bad("d/Tr needs a number");
            const float a = float(std::clamp(k == "d" ? v[0] : 1.0 - v[0], 0.0, 1.0));
            m->baseColorFactor.a = a;
            if (a < 1.0f) m->alphaMode = asset::AlphaMode::Blend;
        } else if (k == "Ns") {
            if (!c.number(v[0]) || !std::isfinite(v[0]) || v[0] < 0) return bad("Ns needs a non-negative number");
            m->roughnessFactor = float(std::sqrt(2.0 / (v[0] + 2.0)));
        } else if (k == "Pr") {
            if (!c.number(v[0]) || !std::isfinite(v[0])) return bad("Pr needs a number");
            m->roughnessFactor = float(std::clamp(v[0], 0.0, 1.0));
        } else if (k == "Pm") {
            if (!c.number(v[0]) || !std::isfinite(v[0])) return bad("Pm needs a number");
            m->metallicFactor = float(std::clamp(v[0], 0.0, 1.0));
        } else if (k == "map_Kd") {
            // Options (-s, -o, -bm ...) may precede the file name; the rest of the line is the name,
            // which may hold spaces.
            const std::string file = textureFileName(c.rest());
            if (file.empty()) return bad("map_Kd without a file name");
            auto texPath = confined(root, path.parent_path(), file, "map_Kd");
            if (!texPath) return bad(texPath.message());
            if (!options.loadImages) continue;
            std::error_code ec;
            const std::filesystem::path key = std::filesystem::weakly_canonical(*texPath, ec);
            if (auto it = out.textureByPath.find(key); !ec && it != out.textureByPath.end()) {
                m->baseColorTexture.texture = it->second;
                continue;
            }
            auto img = readImage(*texPath);
            if (!img) return bad("map_Kd: " + img.message());
            asset::Texture tex;
            tex.image = int(scene.images.size());
            scene.images.push_back(std::move(*img));
            m->baseColorTexture.texture = int(scene.textures.size());
            if (!ec) out.textureByPath[key] = m->baseColorTexture.texture;
            scene.textures.push_back(tex);
        }
    }
    return {};
}

} // namespace

Result<asset::Scene> readObj(const std::filesystem::path& path, const MeshReadOptions& options) {
    const std::string name = path.string();
    auto fail = [&](size_t line, const std::string& what) -> Result<asset::Scene> {
        return makeError(name + (line ? " line " + std::to_string(line) : std::string()) + ": " + what);
    };
    if (!(options.unitToMm > 0) || !std::isfinite(options.unitToMm)) return fail(0, "unit scale must be positive");
    auto data = readFile(path, options.maxFileBytes);
    if (!data) return data.error();
    if (data->empty()) return fail(0, "empty file");
    const std::string_view text(data->data(), data->size());

    // Files the OBJ names must stay in its folder (confine.h).
    std::error_code ec;
    const std::filesystem::path folder = std::filesystem::absolute(path, ec).parent_path();
    const std::filesystem::path root = ec ? std::filesystem::path() : std::filesystem::weakly_canonical(folder, ec);
    if (ec || root.empty()) return fail(0, "cannot resolve the file's folder: " + ec.message());
    asset::Scene scene;
    MtlResult mtl;
    std::vector<glm::vec3> v;
    std::vector<glm::vec4> vc;
    std::vector<glm::vec2> vt;
    std::vector<glm::vec3> vn;
    std::map<int, Builder> builders; // by material index (-1: none)
    Builder* cur = &builders[-1];
    bool anyColour = false;
    std::vector<CornerKey> poly;
    size_t pos = 0, lineNo = 0, triangles = 0;
    while (pos < text.size()) {
        Cursor c{nextLine(text, pos)};
        ++lineNo;
        const std::string_view k = c.word();
        if (k.empty() || k[0] == '#') continue;
        if (k == "v") {
            double x, y, z;
            if (!c.number(x) || !c.number(y) || !c.number(z)) return fail(lineNo, "v needs three numbers");
            const glm::vec3 p(glm::dvec3(x, y, z) * options.unitToMm);
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return fail(lineNo, "NaN or infinite coordinate");
            v.push_back(p);
            double r, g, b;
            if (c.number(r) && c.number(g) && c.number(b)) {
                anyColour = true;
                vc.resize(v.size() - 1, glm::vec4(1.0f));
                // MeshLab-style vertex colours: 0-1 values of 8-bit sRGB.
                vc.push_back(glm::vec4(float(colour::srgbDecode(std::clamp(r, 0.0, 1.0))), float(colour::srgbDecode(std::clamp(g, 0.0, 1.0))),
                                       float(colour::srgbDecode(std::clamp(b, 0.0, 1.0))), 1.0f));
            }
        } else if (k == "vt") {
            double s, t = 0;
            if (!c.number(s)) return fail(lineNo, "vt needs a number");
            c.number(t);
            if (!std::isfinite(s) || !std::isfinite(t)) return fail(lineNo, "NaN texture coordinate");
            vt.push_back(glm::vec2(float(s), float(1.0 - t))); // OBJ: v up; glTF: v down
        } else if (k == "vn") {
            double x, y, z;
            if (!c.number(x) || !c.number(y) || !c.number(z)) return fail(lineNo, "vn needs three numbers");
            glm::vec3 n{float(x), float(y), float(z)};
            const float l = glm::length(n);
            if (!std::isfinite(l)) return fail(lineNo, "NaN normal");
            vn.push_back(l > 0 ? n / l : glm::vec3(0, 0, 1));
        } else if (k == "f") {
            poly.clear();
            for (auto w = c.word(); !w.empty(); w = c.word()) {
                CornerKey key{~0u, ~0u, ~0u};
                size_t field = 0, b = 0;
                for (size_t i = 0; i <= w.size(); ++i) {
                    if (i < w.size() && w[i] != '/') continue;
                    const std::string_view f = w.substr(b, i - b);
                    b = i + 1;
                    if (!f.empty()) {
                        long long idx = 0;
                        auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), idx);
                        if (ec != std::errc() || p != f.data() + f.size() || idx == 0) return fail(lineNo, "bad index '" + std::string(f) + "'");
                        const size_t count = field == 0 ? v.size() : field == 1 ? vt.size() : vn.size();
                        const long long abs = idx < 0 ? (long long)count + idx : idx - 1; // negative: relative (B1 spec)
                        if (abs < 0 || abs >= (long long)count)
                            return fail(lineNo, std::string(field == 0 ? "vertex" : field == 1 ? "texture" : "normal") + " index " +
                                                    std::to_string(idx) + " is out of range (" + std::to_string(count) + " defined so far)");
                        (field == 0 ? key.v : field == 1 ? key.t : key.n) = std::uint32_t(abs);
                    } else if (field == 0) {
                        return fail(lineNo, "face corner without a vertex index");
                    }
                    if (++field > 3) return fail(lineNo, "too many '/' in a face corner");
                }
                poly.push_back(key);
            }
            if (poly.size() < 3) return fail(lineNo, "a face needs at least 3 corners");
            std::uint32_t ids[3];
            auto corner = [&](const CornerKey& key) {
                auto [it, inserted] = cur->ids.try_emplace(key, std::uint32_t(cur->prim.positions.size()));
                if (inserted) {
                    cur->prim.positions.push_back(v[key.v]);
                    cur->prim.uv0.push_back(key.t != ~0u ? vt[key.t] : glm::vec2(0));
                    cur->prim.normals.push_back(key.n != ~0u ? vn[key.n] : glm::vec3(0));
                    cur->prim.colors.push_back(key.v < vc.size() ? vc[key.v] : glm::vec4(1));
                }
                return it->second;
            };
            ids[0] = corner(poly[0]);
            for (size_t j = 1; j + 1 < poly.size(); ++j) { // fan triangulation
                ids[1] = corner(poly[j]);
                ids[2] = corner(poly[j + 1]);
                cur->prim.indices.insert(cur->prim.indices.end(), ids, ids + 3);
                ++triangles;
            }
            if (triangles > options.maxTriangles) return fail(lineNo, "more triangles than the limit");
        } else if (k == "usemtl") {
            const std::string m(c.rest());
            auto it = mtl.byName.find(m);
            cur = &builders[it == mtl.byName.end() ? -1 : it->second]; // unknown materials fall back to the default
        } else if (k == "mtllib") {
            // "mtllib a.mtl b.mtl" names several files (B1 spec); a name with spaces is the whole rest of
            // the line when that names a file.
            const std::string rest(c.rest());
            if (rest.empty()) return fail(lineNo, "mtllib without a file name");
            std::vector<std::string> files{rest};
            auto whole = confined(root, folder, rest, "mtllib");
            if (!whole || !isFile(*whole)) {
                files.clear();
                Cursor w{rest};
                for (auto f = w.word(); !f.empty(); f = w.word()) files.emplace_back(f);
            }
            for (const auto& f : files) {
                auto mtlPath = confined(root, folder, f, "mtllib");
                if (!mtlPath) return fail(lineNo, mtlPath.message());
                std::error_code ec;
                if (!mtl.mtlRead.insert(std::filesystem::weakly_canonical(*mtlPath, ec)).second && !ec) continue;
                auto r = readMtl(*mtlPath, root, scene, mtl, options);
                // The MTL's own message names the MTL; say which OBJ line asked for it (found by fuzz_obj).
                if (!r) return fail(lineNo, "mtllib: " + r.message());
            }
        }
        // o, g, s, l, p and other statements do not change the geometry we keep.
    }
    if (triangles == 0) return fail(0, "no faces");

    asset::Mesh mesh;
    mesh.name = path.stem().string();
    bool anyUv = !vt.empty(), anyNormal = !vn.empty();
    for (auto& [mat, b] : builders) {
        if (b.prim.indices.empty()) continue;
        b.prim.material = mat;
        if (!anyColour) b.prim.colors.clear();
        if (!anyUv) b.prim.uv0.clear();
        bool missingNormal = !anyNormal;
        for (const auto& n : b.prim.normals) missingNormal |= n == glm::vec3(0);
        if (missingNormal) b.prim.normals = asset::computeVertexNormals(b.prim.positions, b.prim.indices);
        mesh.primitives.push_back(std::move(b.prim));
    }
    scene.sourcePath = name;
    scene.meshes.push_back(std::move(mesh));
    asset::Node node;
    node.name = path.stem().string();
    node.mesh = 0;
    scene.nodes.push_back(node);
    scene.roots.push_back(0);
    return scene;
}

} // namespace vitrine
