#include "fuzz_support.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <unistd.h>

namespace vitrine::fuzz {
namespace fs = std::filesystem;

namespace {
fs::path g_scratch;
void removeScratch() {
    std::error_code ec;
    if (!g_scratch.empty()) fs::remove_all(g_scratch, ec);
}
} // namespace

const fs::path& scratchDir() {
    if (g_scratch.empty()) {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/vitrine-fuzz-" + std::to_string(getpid()) + "-XXXXXX";
        if (!mkdtemp(pattern.data())) contractBroken("cannot create a scratch folder from " + pattern);
        g_scratch = pattern;
        std::atexit(removeScratch);
    }
    return g_scratch;
}

fs::path writeScratch(const std::string& name, std::string_view bytes) {
    const fs::path p = scratchDir() / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.close();
    if (!out) contractBroken("cannot write the fuzz input to " + p.string());
    return p;
}

void contractBroken(const std::string& what) {
    std::fprintf(stderr, "vitrine fuzz: contract broken: %s\n", what.c_str());
    std::fflush(stderr);
    std::abort();
}

void checkError(const Error& error, const std::string& file) {
    if (error.message.empty()) contractBroken("an error without a message");
    if (error.message.find(file) == std::string::npos)
        contractBroken("the error message does not name the file '" + file + "': " + error.message);
}

namespace {
template <typename V> void sameLength(const V& v, size_t n, const char* what, const std::string& where) {
    if (!v.empty() && v.size() != n)
        contractBroken(where + ": " + what + " has " + std::to_string(v.size()) + " entries for " + std::to_string(n) + " positions");
}
void inRange(int index, size_t size, const std::string& what) {
    if (index < -1 || (index >= 0 && size_t(index) >= size))
        contractBroken(what + " " + std::to_string(index) + " is out of range (" + std::to_string(size) + ")");
}
void textureRef(const asset::TextureRef& t, const asset::Scene& s, const std::string& where) {
    inRange(t.texture, s.textures.size(), where + ": texture");
    if (t.texCoord < 0 || t.texCoord > 1) contractBroken(where + ": texCoord " + std::to_string(t.texCoord));
}
void image(const ImageData& im, const std::string& where) {
    if (im.empty() && im.bytes.empty()) return; // glTF loadImages = false keeps empty images
    if (im.width <= 0 || im.height <= 0 || im.channels <= 0 || im.bytes.size() != im.sampleCount() * bytesPerSample(im.type))
        contractBroken(where + ": " + std::to_string(im.width) + "x" + std::to_string(im.height) + "x" + std::to_string(im.channels) +
                       " holds " + std::to_string(im.bytes.size()) + " bytes");
}
} // namespace

void checkScene(const asset::Scene& s, bool finitePositions) {
    for (size_t m = 0; m < s.meshes.size(); ++m)
        for (size_t k = 0; k < s.meshes[m].primitives.size(); ++k) {
            const auto& p = s.meshes[m].primitives[k];
            const std::string where = "mesh " + std::to_string(m) + " primitive " + std::to_string(k);
            const size_t n = p.positions.size();
            if (p.indices.size() % 3 != 0) contractBroken(where + ": " + std::to_string(p.indices.size()) + " indices, not triangles");
            for (auto i : p.indices)
                if (i >= n) contractBroken(where + ": index " + std::to_string(i) + " >= " + std::to_string(n) + " positions");
            sameLength(p.normals, n, "normals", where);
            sameLength(p.tangents, n, "tangents", where);
            sameLength(p.uv0, n, "uv0", where);
            sameLength(p.uv1, n, "uv1", where);
            sameLength(p.colors, n, "colors", where);
            inRange(p.material, s.materials.size(), where + ": material");
            if (finitePositions)
                for (const auto& v : p.positions)
                    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) contractBroken(where + ": a non-finite position");
        }
    for (size_t i = 0; i < s.materials.size(); ++i) {
        const auto& m = s.materials[i];
        const std::string where = "material " + std::to_string(i);
        for (const auto* t : {&m.baseColorTexture, &m.metallicRoughnessTexture, &m.normalTexture, &m.occlusionTexture,
                              &m.emissiveTexture, &m.specularTexture, &m.specularColorTexture, &m.diffuseTexture,
                              &m.specularGlossinessTexture, &m.heightTexture, &m.diffuseTransmissionTexture,
                              &m.diffuseTransmissionColorTexture, &m.thicknessTexture})
            textureRef(*t, s, where);
    }
    for (size_t i = 0; i < s.textures.size(); ++i) {
        inRange(s.textures[i].image, s.images.size(), "texture " + std::to_string(i) + ": image");
        inRange(s.textures[i].sampler, s.samplers.size(), "texture " + std::to_string(i) + ": sampler");
    }
    for (size_t i = 0; i < s.images.size(); ++i) image(s.images[i], "image " + std::to_string(i));
    if (s.imageLevels.size() > s.images.size()) contractBroken("more imageLevels than images");
    for (size_t i = 0; i < s.imageLevels.size(); ++i)
        for (size_t l = 0; l < s.imageLevels[i].size(); ++l) image(s.imageLevels[i][l], "image " + std::to_string(i) + " level " + std::to_string(l));
    for (size_t i = 0; i < s.nodes.size(); ++i) {
        const auto& n = s.nodes[i];
        const std::string where = "node " + std::to_string(i);
        inRange(n.mesh, s.meshes.size(), where + ": mesh");
        inRange(n.camera, s.cameras.size(), where + ": camera");
        inRange(n.light, s.lights.size(), where + ": light");
        for (int c : n.children)
            if (c < 0 || size_t(c) >= s.nodes.size()) contractBroken(where + ": child " + std::to_string(c) + " is out of range");
    }
    for (int r : s.roots)
        if (r < 0 || size_t(r) >= s.nodes.size()) contractBroken("root " + std::to_string(r) + " is out of range");
    // What every consumer does first (the renderer, `vitrine master`): flatten the hierarchy and bound it.
    // A cycle the reader let through would hang here (a libFuzzer timeout).
    (void)asset::worldBounds(s);
}

} // namespace vitrine::fuzz
