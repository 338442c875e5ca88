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
#include <set>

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

// textureInfo (glTF 2.0 §5.22), with KHR_texture_transform when the reference has a transform.
json textureRef(const asset::TextureRef& t, const char* scaleName = nullptr) {
    json j = {{"index", t.texture}};
    if (t.texCoord) j["texCoord"] = t.texCoord;
    if (scaleName && t.scale != 1.0f) j[scaleName] = t.scale;
    if (!t.transform.isIdentity()) {
        json x = {{"offset", {t.transform.offset.x, t.transform.offset.y}}, {"rotation", t.transform.rotation},
                  {"scale", {t.transform.scale.x, t.transform.scale.y}}};
        if (t.transform.texCoord) x["texCoord"] = *t.transform.texCoord;
        j["extensions"]["KHR_texture_transform"] = x;
    }
    return j;
}
json vec(const glm::vec3& v) { return {v.x, v.y, v.z}; }
json vec(const glm::vec4& v) { return {v.x, v.y, v.z, v.w}; }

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
    spec.attribute("oiio:UnassociatedAlpha", 1); // straight alpha, as stored (glTF PNGs are not premultiplied)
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
    if (scene.deviationRangeMm) // docs/gltf-extensions.md: COLOR_0 is a deviation map
        w.doc["asset"]["extras"]["vitrine_deviation"] = {{"range_mm", *scene.deviationRangeMm},
                                                         {"scale", "COLOR_0: blue -range_mm, white 0, red +range_mm (signed distance to the master)"}};
    w.doc["buffers"] = json::array();
    w.doc["bufferViews"] = json::array();
    w.doc["accessors"] = json::array();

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

    std::set<std::string> used; // extensionsUsed
    const float toMetres = 1.0f / float(asset::kMetresToMm);
    for (size_t mi = 0; mi < scene.materials.size(); ++mi) {
        const asset::Material& m = scene.materials[mi];
        json j;
        if (!m.name.empty()) j["name"] = m.name;
        const std::string what = name + ": material " + std::to_string(mi) + (m.name.empty() ? "" : " '" + m.name + "'");
        for (const asset::TextureRef* t : {&m.baseColorTexture, &m.metallicRoughnessTexture, &m.normalTexture, &m.occlusionTexture,
                                           &m.emissiveTexture, &m.specularTexture, &m.specularColorTexture, &m.diffuseTexture,
                                           &m.specularGlossinessTexture, &m.heightTexture, &m.diffuseTransmissionTexture,
                                           &m.diffuseTransmissionColorTexture, &m.thicknessTexture})
            if (t->valid() && t->texture >= int(scene.textures.size())) return makeError(what + " refers to a missing texture");
        for (float f : {m.specularFactor, m.ior, m.heightScaleMm, m.heightOffsetMm, m.diffuseTransmissionFactor, m.thicknessFactor,
                        m.glossinessFactor, m.metallicFactor, m.roughnessFactor})
            if (!std::isfinite(f)) return makeError(what + ": a factor is NaN or infinite");
        json ext = json::object();
        json pbr;
        const bool sg = m.workflow == asset::Workflow::SpecularGlossiness;
        const glm::vec4 base = sg ? m.diffuseFactor : m.baseColorFactor;
        pbr["baseColorFactor"] = vec(base);
        const asset::TextureRef& baseTex = sg ? m.diffuseTexture : m.baseColorTexture;
        if (baseTex.valid()) pbr["baseColorTexture"] = textureRef(baseTex);
        // A spec-gloss material is written as its metal-rough approximation too (dielectric, r = 1 - g), for
        // viewers without KHR_materials_pbrSpecularGlossiness.
        pbr["metallicFactor"] = sg ? 0.0f : m.metallicFactor;
        pbr["roughnessFactor"] = sg ? 1.0f - m.glossinessFactor : m.roughnessFactor;
        if (!sg && m.metallicRoughnessTexture.valid()) pbr["metallicRoughnessTexture"] = textureRef(m.metallicRoughnessTexture);
        j["pbrMetallicRoughness"] = pbr;
        if (sg) { // KHR_materials_pbrSpecularGlossiness (archived Khronos extension)
            json e = {{"diffuseFactor", vec(m.diffuseFactor)}, {"specularFactor", vec(m.specularFactorSG)},
                      {"glossinessFactor", m.glossinessFactor}};
            if (m.diffuseTexture.valid()) e["diffuseTexture"] = textureRef(m.diffuseTexture);
            if (m.specularGlossinessTexture.valid()) e["specularGlossinessTexture"] = textureRef(m.specularGlossinessTexture);
            ext["KHR_materials_pbrSpecularGlossiness"] = e;
        }
        if (m.normalTexture.valid()) j["normalTexture"] = textureRef(m.normalTexture, "scale");
        if (m.occlusionTexture.valid()) j["occlusionTexture"] = textureRef(m.occlusionTexture, "strength");
        if (m.emissiveTexture.valid()) j["emissiveTexture"] = textureRef(m.emissiveTexture);
        if (m.emissiveFactor != glm::vec3(0)) j["emissiveFactor"] = vec(m.emissiveFactor);
        if (m.alphaMode != asset::AlphaMode::Opaque) j["alphaMode"] = m.alphaMode == asset::AlphaMode::Mask ? "MASK" : "BLEND";
        if (m.alphaMode == asset::AlphaMode::Mask) j["alphaCutoff"] = m.alphaCutoff;
        if (m.doubleSided) j["doubleSided"] = true;
        if (m.unlit) ext["KHR_materials_unlit"] = json::object();
        if (m.specularFactor != 1.0f || m.specularColorFactor != glm::vec3(1.0f) || m.specularTexture.valid() ||
            m.specularColorTexture.valid()) {
            json e = {{"specularFactor", m.specularFactor}, {"specularColorFactor", vec(m.specularColorFactor)}};
            if (m.specularTexture.valid()) e["specularTexture"] = textureRef(m.specularTexture);
            if (m.specularColorTexture.valid()) e["specularColorTexture"] = textureRef(m.specularColorTexture);
            ext["KHR_materials_specular"] = e;
        }
        if (m.ior != 1.5f) ext["KHR_materials_ior"] = {{"ior", m.ior}};
        const bool transmits = m.diffuseTransmissionFactor != 0.0f || m.diffuseTransmissionTexture.valid();
        if (transmits || m.diffuseTransmissionColorFactor != glm::vec3(1.0f) || m.diffuseTransmissionColorTexture.valid()) {
            json e = {{"diffuseTransmissionFactor", m.diffuseTransmissionFactor},
                      {"diffuseTransmissionColorFactor", vec(m.diffuseTransmissionColorFactor)}};
            if (m.diffuseTransmissionTexture.valid()) e["diffuseTransmissionTexture"] = textureRef(m.diffuseTransmissionTexture);
            if (m.diffuseTransmissionColorTexture.valid())
                e["diffuseTransmissionColorTexture"] = textureRef(m.diffuseTransmissionColorTexture);
            ext["KHR_materials_diffuse_transmission"] = e;
        }
        if (m.thicknessFactor != 0.0f || m.thicknessTexture.valid() || std::isfinite(m.attenuationDistanceMm) ||
            m.attenuationColor != glm::vec3(1.0f)) {
            // KHR_materials_volume: thickness and attenuation distance in the file's metres.
            json e = {{"thicknessFactor", m.thicknessFactor * toMetres}, {"attenuationColor", vec(m.attenuationColor)}};
            if (std::isfinite(m.attenuationDistanceMm)) {
                if (!(m.attenuationDistanceMm > 0.0f)) return makeError(what + ": attenuation distance must be > 0 mm");
                e["attenuationDistance"] = m.attenuationDistanceMm * toMetres;
            }
            if (m.thicknessTexture.valid()) e["thicknessTexture"] = textureRef(m.thicknessTexture);
            ext["KHR_materials_volume"] = e;
        }
        if (m.heightTexture.valid()) { // docs/gltf-extensions.md
            ext["VITRINE_materials_height"] = {{"heightTexture", textureRef(m.heightTexture)},
                                               {"scale", m.heightScaleMm * toMetres},
                                               {"offset", m.heightOffsetMm * toMetres}};
        }
        for (const asset::TextureRef* t : {&m.baseColorTexture, &m.metallicRoughnessTexture, &m.normalTexture, &m.occlusionTexture,
                                           &m.emissiveTexture, &m.specularTexture, &m.specularColorTexture, &m.diffuseTexture,
                                           &m.specularGlossinessTexture, &m.heightTexture, &m.diffuseTransmissionTexture,
                                           &m.diffuseTransmissionColorTexture, &m.thicknessTexture})
            if (t->valid() && !t->transform.isIdentity()) used.insert("KHR_texture_transform");
        for (const auto& [k, v] : ext.items()) used.insert(k);
        if (!ext.empty()) j["extensions"] = ext;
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
        json img = {{"bufferView", bv}, {"mimeType", "image/png"}};
        if (i < options.imageKtx2Uris.size() && !options.imageKtx2Uris[i].empty())
            img["extras"]["vitrine_ktx2"] = options.imageKtx2Uris[i]; // docs/gltf-extensions.md
        w.doc["images"].push_back(img);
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
    if (!used.empty()) w.doc["extensionsUsed"] = used;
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
