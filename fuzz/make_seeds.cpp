// vitrine_fuzz_seeds OUT: writes a small, valid seed corpus for every fuzz target into OUT/<target>/,
// through Vitrine's own writers where there is one (writeGlb, writePly, writeObj, writeKtx2, writeImage,
// saveProfile), so that the fuzzers start from files the readers accept and every optional feature the
// writers know (normals, UVs, colours, tangents, textures, extensions, mip chains) is present in some
// seed. scripts/fuzz.sh adds Debian's models and images (assimp-testmodels, python3-skimage) and the
// test suite's generated files.
#include "vitrine/gltf_writer.h"
#include "vitrine/image.h"
#include "vitrine/ktx2.h"
#include "vitrine/obj_writer.h"
#include "vitrine/pipeline/colour/colour_profile.h"
#include "vitrine/ply_writer.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>

namespace fs = std::filesystem;
using namespace vitrine;

namespace {

bool g_ok = true;
void check(const Result<void>& r) {
    if (!r) std::cerr << "vitrine_fuzz_seeds: " << r.message() << "\n", g_ok = false;
}
void writeBytes(const fs::path& p, std::string_view b) {
    std::ofstream out(p, std::ios::binary);
    out.write(b.data(), std::streamsize(b.size()));
    if (!out) std::cerr << "vitrine_fuzz_seeds: cannot write " << p << "\n", g_ok = false;
}
std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// A unit box (mm), four vertices per face so that normals, UVs and tangents are per face.
asset::Primitive box(float size) {
    asset::Primitive p;
    const glm::vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int a = 0; a < 3; ++a)
        for (float s : {-1.0f, 1.0f}) {
            const glm::vec3 n = axes[a] * s, u = axes[(a + 1) % 3], v = glm::cross(n, u);
            const auto base = std::uint32_t(p.positions.size());
            for (int k = 0; k < 4; ++k) {
                const float du = (k == 1 || k == 2) ? 1.0f : -1.0f, dv = k >= 2 ? 1.0f : -1.0f;
                p.positions.push_back(0.5f * size * (n + du * u + dv * v));
                p.normals.push_back(n);
                p.tangents.push_back(glm::vec4(u, 1.0f));
                p.uv0.push_back(glm::vec2(du > 0, dv > 0));
                p.colors.push_back(glm::vec4(0.2f + 0.3f * a, s > 0 ? 0.8f : 0.1f, 0.5f, 1.0f));
            }
            for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) p.indices.push_back(base + i);
        }
    return p;
}

ImageData pattern(int w, int h, int c, PixelType t) {
    ImageData im(w, h, c, t);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < c; ++k) im.set(x, y, k, float((x * 7 + y * 3 + k * 5) % 11) / 10.0f);
    return im;
}

std::vector<ImageData> mips(int w, int h, int c, PixelType t) {
    std::vector<ImageData> levels;
    for (int i = 0;; ++i) {
        levels.push_back(pattern(std::max(1, w >> i), std::max(1, h >> i), c, t));
        if ((w >> i) <= 1 && (h >> i) <= 1) break;
    }
    return levels;
}

asset::Scene texturedScene() {
    asset::Scene s = asset::sceneFromPrimitive(box(20.0f), "box", "box");
    s.images.push_back(pattern(4, 4, 4, PixelType::U8));
    s.images.push_back(pattern(4, 4, 3, PixelType::U8));
    s.images.push_back(pattern(4, 4, 1, PixelType::U16));
    s.samplers.push_back(asset::Sampler{asset::Filter::Nearest, asset::Filter::Linear, true, asset::Wrap::ClampToEdge,
                                        asset::Wrap::MirroredRepeat});
    for (int i = 0; i < 3; ++i) s.textures.push_back(asset::Texture{i, i == 0 ? 0 : -1});
    asset::Material m;
    m.name = "textured";
    m.baseColorTexture.texture = 0;
    m.baseColorTexture.transform.offset = {0.25f, 0.5f};
    m.baseColorTexture.transform.rotation = 0.3f;
    m.normalTexture.texture = 1;
    m.normalTexture.scale = 0.5f;
    m.heightTexture.texture = 2;
    m.heightScaleMm = 2.0f;
    m.heightOffsetMm = -1.0f;
    m.specularFactor = 0.7f;
    m.ior = 1.45f;
    m.diffuseTransmissionFactor = 0.3f;
    m.thicknessFactor = 4.0f;
    m.attenuationDistanceMm = 5.6f;
    m.alphaMode = asset::AlphaMode::Mask;
    m.doubleSided = true;
    s.materials.push_back(m);
    s.meshes[0].primitives[0].material = 0;
    // A child node with a second instance.
    asset::Node child;
    child.name = "child";
    child.mesh = 0;
    child.local[3] = glm::vec4(30, 0, 0, 1);
    s.nodes.push_back(child);
    s.nodes[0].children.push_back(1);
    return s;
}

std::string base64(std::string_view b) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < b.size(); i += 3) {
        std::uint32_t v = std::uint8_t(b[i]) << 16;
        if (i + 1 < b.size()) v |= std::uint8_t(b[i + 1]) << 8;
        if (i + 2 < b.size()) v |= std::uint8_t(b[i + 2]);
        out += k[(v >> 18) & 63];
        out += k[(v >> 12) & 63];
        out += i + 1 < b.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < b.size() ? k[v & 63] : '=';
    }
    return out;
}

// .glb -> .gltf: the JSON chunk with buffer 0 as a base64 data URI (glTF 2.0 §4.4.3 GLB chunks, §3.9 URIs),
// plus a camera and KHR_lights_punctual lights, which the writer has no use for.
std::string glbToGltf(const std::string& glb) {
    std::uint32_t jsonLen = 0, binLen = 0;
    std::memcpy(&jsonLen, glb.data() + 12, 4);
    const size_t binAt = 20 + jsonLen;
    nlohmann::json j = nlohmann::json::parse(glb.substr(20, jsonLen));
    if (binAt + 8 <= glb.size()) {
        std::memcpy(&binLen, glb.data() + binAt, 4);
        j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(std::string_view(glb).substr(binAt + 8, binLen));
    }
    j["cameras"] = {{{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.01}, {"zfar", 10.0}, {"aspectRatio", 1.5}}}},
                    {{"type", "orthographic"}, {"orthographic", {{"xmag", 1.0}, {"ymag", 1.0}, {"znear", 0.01}, {"zfar", 5.0}}}}};
    j["extensionsUsed"].push_back("KHR_lights_punctual");
    j["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "directional"}, {"intensity", 3.0}, {"color", {1.0, 0.9, 0.8}}},
        {{"type", "point"}, {"intensity", 20.0}, {"range", 4.0}},
        {{"type", "spot"}, {"intensity", 10.0}, {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.6}}}}};
    j["nodes"].push_back({{"name", "camera"}, {"camera", 0}, {"translation", {0.0, 0.0, 1.0}}});
    j["nodes"].push_back({{"name", "light"}, {"extensions", {{"KHR_lights_punctual", {{"light", 2}}}}},
                          {"rotation", {0.0, 0.0, 0.0, 1.0}}, {"scale", {1.0, 1.0, 1.0}}});
    j["scenes"][0]["nodes"].push_back(j["nodes"].size() - 2);
    j["scenes"][0]["nodes"].push_back(j["nodes"].size() - 1);
    return j.dump();
}

// Binary STL (84-byte header and count, 50 bytes a triangle) and ASCII STL of a primitive.
std::pair<std::string, std::string> stl(const asset::Primitive& p) {
    std::string bin(80, ' '), ascii = "solid seed\n";
    const std::uint32_t n = std::uint32_t(p.indices.size() / 3);
    bin.append(reinterpret_cast<const char*>(&n), 4);
    for (std::uint32_t t = 0; t < n; ++t) {
        float v[12] = {0, 0, 1};
        ascii += " facet normal 0 0 1\n  outer loop\n";
        for (int k = 0; k < 3; ++k) {
            const glm::vec3& q = p.positions[p.indices[3 * t + k]];
            v[3 + 3 * k] = q.x, v[4 + 3 * k] = q.y, v[5 + 3 * k] = q.z;
            ascii += "   vertex " + std::to_string(q.x) + " " + std::to_string(q.y) + " " + std::to_string(q.z) + "\n";
        }
        ascii += "  endloop\n endfacet\n";
        bin.append(reinterpret_cast<const char*>(v), sizeof v);
        bin.append(2, '\0');
    }
    ascii += "endsolid seed\n";
    return {bin, ascii};
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: vitrine_fuzz_seeds OUT\n";
        return 2;
    }
    const fs::path out = argv[1];
    for (const char* d : {"gltf", "glb", "ply", "obj", "stl", "ktx2", "image", "colour_profile"}) fs::create_directories(out / d);

    // glTF: a bare box, and a textured box with every extension the writer knows; then as JSON.
    const asset::Scene plain = asset::sceneFromPrimitive(box(10.0f), "plain", "plain");
    check(writeGlb(out / "glb/plain.glb", plain));
    check(writeGlb(out / "glb/textured.glb", texturedScene(), GltfWriteOptions{"seed", "", {"textures/x.ktx2"}}));
    for (const char* n : {"plain", "textured"})
        if (fs::exists(out / "glb" / (std::string(n) + ".glb")))
            writeBytes(out / "gltf" / (std::string(n) + ".gltf"), glbToGltf(readBytes(out / "glb" / (std::string(n) + ".glb"))));

    // PLY: binary (float and double positions) and ASCII, with and without the optional properties.
    asset::Primitive full = box(10.0f), bare = box(10.0f);
    bare.normals.clear(), bare.uv0.clear(), bare.colors.clear(), bare.tangents.clear();
    check(writePly(out / "ply/binary_full.ply", full, PlyWriteOptions{true, false, 1.0, "seed"}));
    check(writePly(out / "ply/binary_double.ply", full, PlyWriteOptions{true, true, 1.0, "seed"}));
    check(writePly(out / "ply/ascii_full.ply", full, PlyWriteOptions{false, false, 1.0, "seed"}));
    check(writePly(out / "ply/ascii_bare.ply", bare, PlyWriteOptions{false, false, 1.0, ""}));

    // OBJ: quads with vertex colours from the writer, then hand-written v/vt/vn forms with a material
    // library (the harness's "OBJ NUL MTL" input, fuzz_mesh.cpp).
    {
        const std::vector<glm::dvec3> pos = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}};
        const std::vector<glm::vec4> col(pos.size(), glm::vec4(0.5f, 0.2f, 0.9f, 1.0f));
        const std::vector<std::uint32_t> sizes = {4, 4}, idx = {0, 1, 2, 3, 0, 1, 5, 4};
        check(writeObj(out / "obj/quads.obj", pos, col, sizes, idx, ObjWriteOptions{1.0, "seed"}));
        const std::string obj = "mtllib m.mtl\no box\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 0.5 0.5 0.5\n"
                                "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                                "usemtl red\nf 1/1/1 2/2/1 3/3/1 4/4/1\nusemtl tex\nf -4//1 -2//1 -1//1\ng rest\ns 1\nf 1 3 4\n";
        const std::string mtl = "newmtl red\nKd 0.8 0.1 0.1\nNs 50\nd 0.5\nnewmtl tex\nKd 1 1 1\nPr 0.4\nPm 0.1\nTr 0.2\n"
                                "map_Kd -s 1 1 1 t.png\n";
        writeBytes(out / "obj/materials.obj", obj + std::string(1, '\0') + mtl);
    }

    // STL: binary and ASCII.
    const auto [stlBin, stlAscii] = stl(bare);
    writeBytes(out / "stl/box_binary.stl", stlBin);
    writeBytes(out / "stl/box_ascii.stl", stlAscii);

    // KTX2: every format the reader takes (ktx2.h), with full mip chains, Zstandard-supercompressed (the
    // writer's default), and two raw ones for supercompressionScheme 0.
    const Ktx2WriteOptions raw{.supercompression = Ktx2Supercompression::None};
    check(writeKtx2(out / "ktx2/rgba8_raw.ktx2", mips(4, 4, 4, PixelType::U8), Ktx2Encoding::Linear, raw));
    check(writeKtx2(out / "ktx2/r16_raw.ktx2", mips(4, 2, 1, PixelType::U16), Ktx2Encoding::Linear, raw));
    check(writeKtx2(out / "ktx2/rgba8_srgb.ktx2", mips(8, 4, 4, PixelType::U8), Ktx2Encoding::Srgb));
    check(writeKtx2(out / "ktx2/rgba8.ktx2", mips(4, 4, 4, PixelType::U8), Ktx2Encoding::Linear));
    check(writeKtx2(out / "ktx2/rg8.ktx2", mips(4, 8, 2, PixelType::U8), Ktx2Encoding::Linear));
    check(writeKtx2(out / "ktx2/r8.ktx2", mips(2, 2, 1, PixelType::U8), Ktx2Encoding::Linear));
    check(writeKtx2(out / "ktx2/r16.ktx2", mips(4, 2, 1, PixelType::U16), Ktx2Encoding::Linear));
    check(writeKtx2(out / "ktx2/rg16.ktx2", mips(2, 2, 2, PixelType::U16), Ktx2Encoding::Linear));
    check(writeKtx2(out / "ktx2/rgba16.ktx2", mips(4, 4, 4, PixelType::U16), Ktx2Encoding::Linear));

    // Images: each format readImageFromMemory sniffs, small, several channel counts and sample types.
    check(writeImage(out / "image/rgba8.png", pattern(6, 5, 4, PixelType::U8)));
    check(writeImage(out / "image/grey16.png", pattern(5, 3, 1, PixelType::U16)));
    check(writeImage(out / "image/rgb.jpg", pattern(8, 8, 3, PixelType::U8)));
    check(writeImage(out / "image/rgb16.tif", pattern(4, 4, 3, PixelType::U16)));
    check(writeImage(out / "image/rgba.exr", pattern(4, 4, 4, PixelType::F32)));
    check(writeImage(out / "image/rgb.hdr", pattern(4, 4, 3, PixelType::F32)));
    check(writeImage(out / "image/rgb.bmp", pattern(4, 3, 3, PixelType::U8)));

    // Colour profiles: one per fitted method, as `vitrine color calibrate` writes them.
    for (auto method : pipeline::colour::kAllFitMethods) {
        pipeline::colour::Calibration c;
        c.model.method = method;
        c.model.gains = {1.1, 1.0, 0.9};
        c.model.toneExponent = 1.2;
        const int terms = pipeline::colour::termCount(method);
        for (int r = 0; r < 3; ++r)
            for (int t = 0; t < terms; ++t) c.model.matrix.push_back(r == t ? 0.9 : 0.01 * (t + 1));
        c.encoding = method == pipeline::colour::FitMethod::Linear ? pipeline::colour::InputEncoding::Srgb
                                                                   : pipeline::colour::InputEncoding::Linear;
        c.report.reference = "xrite2014";
        c.report.method = pipeline::colour::fitMethodName(method);
        check(pipeline::colour::saveProfile(out / "colour_profile" / (c.report.method + ".json"), c));
    }
    return g_ok ? 0 : 1;
}
