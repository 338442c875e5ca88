// .glb writer (glTF 2.0 §4.4 "Binary glTF Layout"): a 12-byte header, a JSON chunk padded with
// spaces and a BIN chunk padded with zeros, both to 4 bytes.
#include "vitrine/gltf_writer.h"

#include "vitrine/atomic_file.h"
#include "vitrine/image.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>

namespace vitrine {
namespace {

using json = nlohmann::json;

constexpr int kFloat = 5126, kUint = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

struct Writer {
    json doc;
    std::vector<char> bin;

    void align() { while (bin.size() % 4) bin.push_back(0); }
    int view(const void* data, size_t bytes, int target) {
        align();
        json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
        if (target) v["target"] = target;
        bin.insert(bin.end(), static_cast<const char*>(data), static_cast<const char*>(data) + bytes);
        doc["bufferViews"].push_back(v);
        return int(doc["bufferViews"].size()) - 1;
    }
    template <typename V> int attribute(const std::vector<V>& values, const char* type, bool bounds = false) {
        const int bv = view(values.data(), values.size() * sizeof(V), kArrayBuffer);
        json a = {{"bufferView", bv}, {"componentType", kFloat}, {"count", values.size()}, {"type", type}};
        if (bounds) {
            constexpr int n = sizeof(V) / sizeof(float);
            std::vector<float> mn(n, INFINITY), mx(n, -INFINITY);
            for (const V& v : values)
                for (int k = 0; k < n; ++k) mn[k] = std::min(mn[k], v[k]), mx[k] = std::max(mx[k], v[k]);
            a["min"] = mn;
            a["max"] = mx;
        }
        doc["accessors"].push_back(a);
        return int(doc["accessors"].size()) - 1;
    }
};

json textureRef(const asset::TextureRef& t, const char* scaleName = nullptr) {
    json j = {{"index", t.texture}};
    if (t.texCoord) j["texCoord"] = t.texCoord;
    if (scaleName && t.scale != 1.0f) j[scaleName] = t.scale;
    return j;
}

int glFilter(asset::Filter f) { return f == asset::Filter::Nearest ? 9728 : 9729; }
int glWrap(asset::Wrap w) { return w == asset::Wrap::Repeat ? 10497 : w == asset::Wrap::ClampToEdge ? 33071 : 33648; }

// PNG bytes of an image, encoded in memory through OpenImageIO's IOVecOutput proxy.
Result<std::vector<char>> encodePng(const ImageData& image, const std::string& name) {
    if (image.empty() || image.bytes.size() != image.sampleCount() * bytesPerSample(image.type) || image.channels < 1 || image.channels > 4)
        return makeError(name + ": an image is empty or inconsistent");
    ImageData img = image;
    if (img.type == PixelType::F32) { // PNG holds integers: quantise to 8 bits
        ImageData u8(img.width, img.height, img.channels, PixelType::U8);
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                for (int c = 0; c < img.channels; ++c) u8.set(x, y, c, img.get(x, y, c));
        img = std::move(u8);
    }
    const OIIO::TypeDesc td = img.type == PixelType::U8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16;
    std::vector<unsigned char> buf;
    OIIO::Filesystem::IOVecOutput proxy(buf);
    auto out = OIIO::ImageOutput::create("x.png");
    if (!out) return makeError(name + ": no PNG encoder");
    OIIO::ImageSpec spec(img.width, img.height, img.channels, td);
    if (!out->set_ioproxy(&proxy) || !out->open("x.png", spec) || !out->write_image(td, img.bytes.data()) || !out->close())
        return makeError(name + ": cannot encode PNG: " + out->geterror());
    return std::vector<char>(buf.begin(), buf.end());
}

} // namespace

Result<void> writeGlb(const std::filesystem::path& path, const asset::Scene& scene, const GltfWriteOptions& options) {
    const std::string name = path.string();
    Writer w;
    w.doc["asset"] = {{"version", "2.0"}, {"generator", options.generator}};
    if (!options.copyright.empty()) w.doc["asset"]["copyright"] = options.copyright;
    w.doc["buffers"] = json::array();
    w.doc["bufferViews"] = json::array();
    w.doc["accessors"] = json::array();
    bool unlitUsed = false;

    for (size_t mi = 0; mi < scene.meshes.size(); ++mi) {
        json mesh = {{"primitives", json::array()}};
        if (!scene.meshes[mi].name.empty()) mesh["name"] = scene.meshes[mi].name;
        for (const asset::Primitive& p : scene.meshes[mi].primitives) {
            const size_t n = p.positions.size();
            if (n == 0 || p.indices.empty()) return makeError(name + ": mesh " + std::to_string(mi) + " has an empty primitive");
            for (auto i : p.indices)
                if (i >= n) return makeError(name + ": mesh " + std::to_string(mi) + ": index " + std::to_string(i) + " out of range");
            if (p.material >= int(scene.materials.size())) return makeError(name + ": primitive refers to a missing material");
            std::vector<glm::vec3> metres(n);
            for (size_t i = 0; i < n; ++i) {
                metres[i] = p.positions[i] / float(asset::kMetresToMm);
                if (!std::isfinite(metres[i].x) || !std::isfinite(metres[i].y) || !std::isfinite(metres[i].z))
                    return makeError(name + ": mesh " + std::to_string(mi) + ": NaN or infinite position");
            }
            json attrs;
            attrs["POSITION"] = w.attribute(metres, "VEC3", true);
            if (p.normals.size() == n) {
                std::vector<glm::vec3> nn(p.normals); // the validator wants unit length
                for (auto& v : nn) { const float l = glm::length(v); v = l > 0 && std::isfinite(l) ? v / l : glm::vec3(0, 0, 1); }
                attrs["NORMAL"] = w.attribute(nn, "VEC3");
            }
            if (p.tangents.size() == n) attrs["TANGENT"] = w.attribute(p.tangents, "VEC4");
            if (p.uv0.size() == n) attrs["TEXCOORD_0"] = w.attribute(p.uv0, "VEC2");
            if (p.uv1.size() == n) attrs["TEXCOORD_1"] = w.attribute(p.uv1, "VEC2");
            if (p.colors.size() == n) {
                std::vector<glm::vec4> c(p.colors);
                for (auto& v : c) v = glm::clamp(v, glm::vec4(0), glm::vec4(1)); // COLOR_0 floats are [0,1]
                attrs["COLOR_0"] = w.attribute(c, "VEC4");
            }
            const int ibv = w.view(p.indices.data(), p.indices.size() * 4, kElementArrayBuffer);
            w.doc["accessors"].push_back({{"bufferView", ibv}, {"componentType", kUint}, {"count", p.indices.size()}, {"type", "SCALAR"}});
            json prim = {{"attributes", attrs}, {"indices", int(w.doc["accessors"].size()) - 1}, {"mode", 4}};
            if (p.material >= 0) prim["material"] = p.material;
            mesh["primitives"].push_back(prim);
        }
        w.doc["meshes"].push_back(mesh);
    }

    for (const asset::Material& m : scene.materials) {
        json j;
        if (!m.name.empty()) j["name"] = m.name;
        json pbr;
        const bool sg = m.workflow == asset::Workflow::SpecularGlossiness;
        const glm::vec4 base = sg ? m.diffuseFactor : m.baseColorFactor;
        pbr["baseColorFactor"] = {base.r, base.g, base.b, base.a};
        const asset::TextureRef& baseTex = sg ? m.diffuseTexture : m.baseColorTexture;
        if (baseTex.valid()) pbr["baseColorTexture"] = textureRef(baseTex);
        // A spec-gloss material is written as its metal-rough approximation: dielectric, r = 1 - g.
        pbr["metallicFactor"] = sg ? 0.0f : m.metallicFactor;
        pbr["roughnessFactor"] = sg ? 1.0f - m.glossinessFactor : m.roughnessFactor;
        if (!sg && m.metallicRoughnessTexture.valid()) pbr["metallicRoughnessTexture"] = textureRef(m.metallicRoughnessTexture);
        j["pbrMetallicRoughness"] = pbr;
        if (m.normalTexture.valid()) j["normalTexture"] = textureRef(m.normalTexture, "scale");
        if (m.occlusionTexture.valid()) j["occlusionTexture"] = textureRef(m.occlusionTexture, "strength");
        if (m.emissiveTexture.valid()) j["emissiveTexture"] = textureRef(m.emissiveTexture);
        if (m.emissiveFactor != glm::vec3(0)) j["emissiveFactor"] = {m.emissiveFactor.r, m.emissiveFactor.g, m.emissiveFactor.b};
        if (m.alphaMode != asset::AlphaMode::Opaque) j["alphaMode"] = m.alphaMode == asset::AlphaMode::Mask ? "MASK" : "BLEND";
        if (m.alphaMode == asset::AlphaMode::Mask) j["alphaCutoff"] = m.alphaCutoff;
        if (m.doubleSided) j["doubleSided"] = true;
        if (m.unlit) { j["extensions"]["KHR_materials_unlit"] = json::object(); unlitUsed = true; }
        for (const asset::TextureRef* t : {&baseTex, &m.metallicRoughnessTexture, &m.normalTexture, &m.occlusionTexture, &m.emissiveTexture})
            if (t->valid() && t->texture >= int(scene.textures.size())) return makeError(name + ": material '" + m.name + "' refers to a missing texture");
        w.doc["materials"].push_back(j);
    }
    for (const asset::Sampler& s : scene.samplers) {
        const int min = s.mipmaps ? (s.minFilter == asset::Filter::Nearest ? 9986 : 9987) : glFilter(s.minFilter);
        w.doc["samplers"].push_back({{"magFilter", glFilter(s.magFilter)}, {"minFilter", min}, {"wrapS", glWrap(s.wrapS)}, {"wrapT", glWrap(s.wrapT)}});
    }
    for (size_t i = 0; i < scene.images.size(); ++i) {
        auto png = encodePng(scene.images[i], name);
        if (!png) return png.error();
        const int bv = w.view(png->data(), png->size(), 0);
        w.doc["images"].push_back({{"bufferView", bv}, {"mimeType", "image/png"}});
    }
    for (const asset::Texture& t : scene.textures) {
        if (t.image < 0 || t.image >= int(scene.images.size())) return makeError(name + ": a texture has no image");
        json j = {{"source", t.image}};
        if (t.sampler >= 0) {
            if (t.sampler >= int(scene.samplers.size())) return makeError(name + ": a texture refers to a missing sampler");
            j["sampler"] = t.sampler;
        }
        w.doc["textures"].push_back(j);
    }
    for (const asset::Node& nd : scene.nodes) {
        json j;
        if (!nd.name.empty()) j["name"] = nd.name;
        glm::mat4 m = nd.local;
        m[3] = glm::vec4(glm::vec3(m[3]) / float(asset::kMetresToMm), m[3][3]); // translation mm -> m
        if (m != glm::mat4(1.0f)) {
            std::vector<float> a(16);
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) a[c * 4 + r] = m[c][r];
            j["matrix"] = a;
        }
        if (nd.mesh >= 0) {
            if (nd.mesh >= int(scene.meshes.size())) return makeError(name + ": a node refers to a missing mesh");
            j["mesh"] = nd.mesh;
        }
        if (!nd.children.empty()) j["children"] = nd.children;
        w.doc["nodes"].push_back(j);
    }
    if (!scene.roots.empty()) {
        w.doc["scenes"] = json::array({json{{"nodes", scene.roots}}});
        w.doc["scene"] = 0;
    }
    if (unlitUsed) w.doc["extensionsUsed"] = {"KHR_materials_unlit"};
    w.align();
    w.doc["buffers"].push_back({{"byteLength", w.bin.size()}});

    std::string js = w.doc.dump();
    while (js.size() % 4) js.push_back(' ');
    std::vector<char> out;
    auto u32 = [&](std::uint32_t v) { char b[4]; std::memcpy(b, &v, 4); out.insert(out.end(), b, b + 4); };
    const size_t total = 12 + 8 + js.size() + 8 + w.bin.size();
    if (total > 0xFFFFFFFFull) return makeError(name + ": the scene is larger than a .glb can hold (4 GiB)");
    u32(0x46546C67); // "glTF"
    u32(2);
    u32(std::uint32_t(total));
    u32(std::uint32_t(js.size()));
    u32(0x4E4F534A); // "JSON"
    out.insert(out.end(), js.begin(), js.end());
    u32(std::uint32_t(w.bin.size()));
    u32(0x004E4942); // "BIN\0"
    out.insert(out.end(), w.bin.begin(), w.bin.end());
    return writeFileAtomically(path, std::span<const char>(out.data(), out.size()));
}

} // namespace vitrine
