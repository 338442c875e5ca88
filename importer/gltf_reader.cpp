// glTF 2.0 reader: tinygltf parses the JSON/GLB container; everything it hands over is validated here
// before it enters the asset model (docs/platform.md: tinygltf 2.7 accepts out-of-range indices).
#include "vitrine/gltf_reader.h"

#include "confine.h"
#include "gltf_accessor.h"
#include "vitrine/atomic_file.h"
#include "vitrine/checked.h"
#include "vitrine/ktx2.h"
#include "vitrine/tangents.h"

#include <glm/gtc/type_ptr.hpp>
#include <tiny_gltf.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>

namespace vitrine {
namespace fs = std::filesystem;
namespace {

// --- file access: every external URI must resolve inside the asset's folder -------------------------

struct FsContext {
    fs::path root;        // canonical folder of the .gltf/.glb
    size_t maxBytes = 0;  // per file
    size_t maxTotalBytes = 0, totalBytes = 0; // all reads together
    std::string firstError;
};

bool insideRoot(const fs::path& root, const fs::path& p) { return detail::insideFolder(root, p); }

bool fsFileExists(const std::string& path, void* user) {
    auto* ctx = static_cast<FsContext*>(user);
    // tinygltf probes the bare URI as well as the URI joined to the asset folder (absolute here);
    // only the joined path says where the URI really points.
    if (!fs::path(path).is_absolute()) return false;
    if (!insideRoot(ctx->root, path)) {
        if (ctx->firstError.empty())
            ctx->firstError = "URI '" + fs::path(path).lexically_relative(ctx->root).string() + "' leaves the asset's folder " + ctx->root.string();
        return false;
    }
    std::error_code ec;
    return fs::is_regular_file(path, ec);
}

// Identity: no "~" or environment-variable expansion of URIs (tinygltf's default does wordexp).
std::string fsExpand(const std::string& path, void*) { return path; }

bool fsReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    auto* ctx = static_cast<FsContext*>(user);
    auto fail = [&](const std::string& m) {
        if (ctx->firstError.empty()) ctx->firstError = m;
        if (err) *err += m + "\n";
        return false;
    };
    if (!insideRoot(ctx->root, path))
        return fail("URI '" + fs::path(path).lexically_relative(ctx->root).string() + "' leaves the asset's folder " + ctx->root.string());
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (!ec && size > ctx->maxTotalBytes - std::min(ctx->totalBytes, ctx->maxTotalBytes))
        return fail("URI '" + fs::path(path).lexically_relative(ctx->root).string() + "' would bring the external files read to " +
                    std::to_string(ctx->totalBytes + size) + " bytes, over the limit of " + std::to_string(ctx->maxTotalBytes));
    auto data = readFile(path, ctx->maxBytes);
    if (!data) return fail(data.message());
    ctx->totalBytes += data->size();
    out->assign(data->begin(), data->end());
    return true;
}

bool fsWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err = "the glTF reader never writes files";
    return false;
}

// Images are kept encoded by tinygltf and decoded by OpenImageIO afterwards.
struct ImageCapture {
    const tinygltf::Model* model = nullptr; // the model being parsed: its buffers and views are already read
    std::map<int, std::vector<std::uint8_t>> encoded;
    std::string firstError;
};
bool captureImage(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int, const unsigned char* bytes,
                  int size, void* user) {
    auto* capture = static_cast<ImageCapture*>(user);
    if (image->bufferView < 0) { // a data: or file URI, decoded into a vector of exactly `size` bytes
        capture->encoded[index].assign(bytes, bytes + size);
        return true;
    }
    // tinygltf 2.7 passes &buffer.data[byteOffset] and byteLength of an image's bufferView without
    // checking them against the buffer (found by fuzz_gltf: a heap over-read), so take the bytes from the
    // buffer here, after checking the view lies inside it (glTF 2.0 §5.11 bufferView.byteLength).
    const auto& view = capture->model->bufferViews.at(size_t(image->bufferView)); // index checked by tinygltf
    const auto& buffer = capture->model->buffers.at(size_t(view.buffer));
    if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset) {
        const std::string m = "image " + std::to_string(index) + ": bufferView " + std::to_string(image->bufferView) +
                              " (bytes " + std::to_string(view.byteOffset) + "+" + std::to_string(view.byteLength) +
                              ") lies outside buffer " + std::to_string(view.buffer) + " (" + std::to_string(buffer.data.size()) +
                              " bytes)";
        if (capture->firstError.empty()) capture->firstError = m;
        if (err) *err += m + "\n";
        return false;
    }
    const auto* begin = buffer.data.data() + view.byteOffset;
    capture->encoded[index].assign(begin, begin + view.byteLength);
    return true;
}

// --- small JSON helpers for extensions tinygltf leaves as generic Values ----------------------------

double number(const tinygltf::Value& obj, const char* key, double fallback) {
    if (!obj.IsObject() || !obj.Has(key)) return fallback;
    const auto& v = obj.Get(key);
    return v.IsNumber() || v.IsInt() ? v.GetNumberAsDouble() : fallback;
}

// An integer-valued key (an index, a texCoord): absent is `fallback`; a non-number, a fraction or a value
// outside [lo, hi] is an error (converting such a double to int is undefined behaviour).
Result<int> integer(const tinygltf::Value& obj, const char* key, int fallback, int lo, int hi, const std::string& what) {
    if (!obj.IsObject() || !obj.Has(key)) return fallback;
    const auto& v = obj.Get(key);
    if (!(v.IsNumber() || v.IsInt())) return makeError(what + ": '" + key + "' is not a number");
    return checkedInt<int>(v.GetNumberAsDouble(), lo, hi, what + ": '" + std::string(key) + "'");
}

template <int N> glm::vec<N, float> vecN(const tinygltf::Value& obj, const char* key, glm::vec<N, float> fallback) {
    if (!obj.IsObject() || !obj.Has(key)) return fallback;
    const auto& v = obj.Get(key);
    if (!v.IsArray() || v.ArrayLen() != size_t(N)) return fallback;
    glm::vec<N, float> out;
    for (int i = 0; i < N; ++i) out[i] = float(v.Get(i).GetNumberAsDouble());
    return out;
}

class Reader {
public:
    Reader(const tinygltf::Model& m, const GltfReadOptions& o, std::string file, gltf::DecodeBudget b)
        : model(m), options(o), file(std::move(file)), budget(std::move(b)) {}

    Result<asset::Scene> run(ImageCapture& images);

private:
    const tinygltf::Model& model;
    const GltfReadOptions& options;
    std::string file;
    asset::Scene scene;
    size_t totalTriangles = 0;
    gltf::DecodeBudget budget;

    Error fail(const std::string& what) const { return makeError(file + ": " + what); }

    Result<asset::TextureRef> textureRef(int index, int texCoord, const tinygltf::ExtensionMap& ext, float scale,
                                         const std::string& what);
    Result<asset::TextureRef> textureRefFromValue(const tinygltf::Value& v, const std::string& what);
    Result<void> readMaterial(const tinygltf::Material& m, int index);
    Result<void> readPrimitive(const tinygltf::Primitive& p, const std::string& what, asset::Mesh& mesh);
    Result<void> readNodes();
    void loadKtx2Levels();
};

// images[i].extras.vitrine_ktx2 (docs/gltf-extensions.md): the image's KTX2 mip chain, a relative URI
// resolved against the glTF file's folder that may climb at most one level (OUT/derived/low.glb ->
// OUT/textures/low_diffuse.ktx2). Any problem is a warning: the embedded level 0 still works.
void Reader::loadKtx2Levels() {
    const fs::path folder = fs::absolute(fs::path(file)).parent_path();
    std::error_code ec;
    const fs::path allowed = fs::weakly_canonical(folder / "..", ec);
    for (size_t i = 0; i < model.images.size() && i < scene.images.size(); ++i) {
        const auto& extras = model.images[i].extras;
        if (!extras.IsObject() || !extras.Has("vitrine_ktx2")) continue;
        const std::string what = file + ": image " + std::to_string(i) + ": vitrine_ktx2 ";
        const auto& v = extras.Get("vitrine_ktx2");
        if (!v.IsString() || v.Get<std::string>().empty()) {
            scene.warnings.push_back(what + "is not a non-empty string; mip levels will be generated");
            continue;
        }
        const std::string uri = v.Get<std::string>();
        const fs::path rel(uri);
        if (rel.is_absolute() || rel.has_root_name() || uri.find(':') != std::string::npos) {
            scene.warnings.push_back(what + "'" + uri + "' is not a relative path; ignored");
            continue;
        }
        const fs::path target = fs::weakly_canonical(folder / rel, ec);
        if (ec || allowed.empty() || !insideRoot(allowed, target)) {
            scene.warnings.push_back(what + "'" + uri + "' leaves the package (at most one folder up from " +
                                     folder.string() + "); ignored");
            continue;
        }
        auto k = readKtx2(target);
        if (!k) {
            scene.warnings.push_back(what + "'" + uri + "': " + k.message() + "; mip levels will be generated");
            continue;
        }
        const ImageData& base = scene.images[i];
        if (k->levels[0].width != base.width || k->levels[0].height != base.height) {
            scene.warnings.push_back(what + "'" + uri + "' is " + std::to_string(k->levels[0].width) + "x" +
                                     std::to_string(k->levels[0].height) + " but the image is " + std::to_string(base.width) +
                                     "x" + std::to_string(base.height) + "; ignored");
            continue;
        }
        if (scene.imageLevels.size() < scene.images.size()) scene.imageLevels.resize(scene.images.size());
        scene.imageLevels[i] = std::move(k->levels);
    }
}

Result<asset::TextureRef> Reader::textureRef(int index, int texCoord, const tinygltf::ExtensionMap& ext, float scale,
                                             const std::string& what) {
    asset::TextureRef ref;
    if (index < 0) return ref;
    if (size_t(index) >= model.textures.size())
        return fail(what + ": texture " + std::to_string(index) + " does not exist");
    if (texCoord < 0 || texCoord > 1) return fail(what + ": TEXCOORD_" + std::to_string(texCoord) + " is not supported (0 or 1)");
    ref.texture = index;
    ref.texCoord = texCoord;
    ref.scale = scale;
    if (auto it = ext.find("KHR_texture_transform"); it != ext.end()) {
        const auto& t = it->second;
        ref.transform.offset = vecN<2>(t, "offset", glm::vec2(0.0f));
        ref.transform.rotation = float(number(t, "rotation", 0.0));
        ref.transform.scale = vecN<2>(t, "scale", glm::vec2(1.0f));
        if (t.Has("texCoord")) {
            auto tc = integer(t, "texCoord", 0, 0, 1, what + ": KHR_texture_transform");
            if (!tc) return fail(tc.message() + " (TEXCOORD_0 or _1 are supported)");
            ref.transform.texCoord = *tc;
        }
    }
    return ref;
}

Result<asset::TextureRef> Reader::textureRefFromValue(const tinygltf::Value& v, const std::string& what) {
    if (!v.IsObject() || !v.Has("index")) return fail(what + ": texture reference without an index");
    tinygltf::ExtensionMap ext;
    if (v.Has("extensions") && v.Get("extensions").IsObject()) {
        const auto& e = v.Get("extensions");
        for (const auto& key : e.Keys()) ext[key] = e.Get(key);
    }
    auto index = integer(v, "index", -1, 0, std::numeric_limits<int>::max(), what + ": texture reference");
    if (!index) return fail(index.message());
    auto texCoord = integer(v, "texCoord", 0, 0, 1, what + ": texture reference");
    if (!texCoord) return fail(texCoord.message() + " (TEXCOORD_0 or _1 are supported)");
    return textureRef(*index, *texCoord, ext, 1.0f, what);
}

Result<void> Reader::readMaterial(const tinygltf::Material& m, int index) {
    const std::string what = "material " + std::to_string(index) + (m.name.empty() ? "" : " '" + m.name + "'");
    asset::Material mat;
    mat.name = m.name;
    const auto& pbr = m.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4) mat.baseColorFactor = glm::make_vec4(pbr.baseColorFactor.data());
    mat.metallicFactor = float(pbr.metallicFactor);
    mat.roughnessFactor = float(pbr.roughnessFactor);
    auto assign = [&](asset::TextureRef& dst, Result<asset::TextureRef> r) -> bool {
        if (!r) return false;
        dst = *r;
        return true;
    };
    Result<asset::TextureRef> r = asset::TextureRef{};
#define VITRINE_TEX(dst, expr) \
    if (!assign(dst, r = (expr))) return r.error();
    VITRINE_TEX(mat.baseColorTexture, textureRef(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                                 pbr.baseColorTexture.extensions, 1.0f, what + " baseColorTexture"))
    VITRINE_TEX(mat.metallicRoughnessTexture,
                textureRef(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                           pbr.metallicRoughnessTexture.extensions, 1.0f, what + " metallicRoughnessTexture"))
    VITRINE_TEX(mat.normalTexture, textureRef(m.normalTexture.index, m.normalTexture.texCoord, m.normalTexture.extensions,
                                              float(m.normalTexture.scale), what + " normalTexture"))
    VITRINE_TEX(mat.occlusionTexture,
                textureRef(m.occlusionTexture.index, m.occlusionTexture.texCoord, m.occlusionTexture.extensions,
                           float(m.occlusionTexture.strength), what + " occlusionTexture"))
    VITRINE_TEX(mat.emissiveTexture, textureRef(m.emissiveTexture.index, m.emissiveTexture.texCoord,
                                                m.emissiveTexture.extensions, 1.0f, what + " emissiveTexture"))
    if (m.emissiveFactor.size() == 3) mat.emissiveFactor = glm::make_vec3(m.emissiveFactor.data());
    if (m.alphaMode == "MASK") mat.alphaMode = asset::AlphaMode::Mask;
    else if (m.alphaMode == "BLEND") mat.alphaMode = asset::AlphaMode::Blend;
    else if (!m.alphaMode.empty() && m.alphaMode != "OPAQUE") return fail(what + ": unknown alphaMode '" + m.alphaMode + "'");
    mat.alphaCutoff = float(m.alphaCutoff);
    mat.doubleSided = m.doubleSided;

    for (const auto& [name, v] : m.extensions) {
        if (name == "KHR_materials_specular") {
            mat.specularFactor = float(number(v, "specularFactor", 1.0));
            mat.specularColorFactor = vecN<3>(v, "specularColorFactor", glm::vec3(1.0f));
            if (v.Has("specularTexture")) VITRINE_TEX(mat.specularTexture, textureRefFromValue(v.Get("specularTexture"), what + " specularTexture"))
            if (v.Has("specularColorTexture"))
                VITRINE_TEX(mat.specularColorTexture, textureRefFromValue(v.Get("specularColorTexture"), what + " specularColorTexture"))
        } else if (name == "KHR_materials_ior") {
            mat.ior = float(number(v, "ior", 1.5));
        } else if (name == "KHR_materials_unlit") {
            mat.unlit = true;
        } else if (name == "KHR_materials_pbrSpecularGlossiness") {
            mat.workflow = asset::Workflow::SpecularGlossiness;
            mat.diffuseFactor = vecN<4>(v, "diffuseFactor", glm::vec4(1.0f));
            mat.specularFactorSG = vecN<3>(v, "specularFactor", glm::vec3(1.0f));
            mat.glossinessFactor = float(number(v, "glossinessFactor", 1.0));
            if (v.Has("diffuseTexture")) VITRINE_TEX(mat.diffuseTexture, textureRefFromValue(v.Get("diffuseTexture"), what + " diffuseTexture"))
            if (v.Has("specularGlossinessTexture"))
                VITRINE_TEX(mat.specularGlossinessTexture,
                            textureRefFromValue(v.Get("specularGlossinessTexture"), what + " specularGlossinessTexture"))
        } else if (name == "KHR_materials_diffuse_transmission") {
            mat.diffuseTransmissionFactor = float(number(v, "diffuseTransmissionFactor", 0.0));
            mat.diffuseTransmissionColorFactor = vecN<3>(v, "diffuseTransmissionColorFactor", glm::vec3(1.0f));
            if (v.Has("diffuseTransmissionTexture"))
                VITRINE_TEX(mat.diffuseTransmissionTexture,
                            textureRefFromValue(v.Get("diffuseTransmissionTexture"), what + " diffuseTransmissionTexture"))
            if (v.Has("diffuseTransmissionColorTexture"))
                VITRINE_TEX(mat.diffuseTransmissionColorTexture,
                            textureRefFromValue(v.Get("diffuseTransmissionColorTexture"), what + " diffuseTransmissionColorTexture"))
        } else if (name == "KHR_materials_volume") {
            // Thickness and attenuation distance are metres in the file, mm in the asset model.
            mat.thicknessFactor = float(number(v, "thicknessFactor", 0.0) * asset::kMetresToMm);
            if (v.Has("attenuationDistance"))
                mat.attenuationDistanceMm = float(number(v, "attenuationDistance", 0.0) * asset::kMetresToMm);
            mat.attenuationColor = vecN<3>(v, "attenuationColor", glm::vec3(1.0f));
            if (v.Has("thicknessTexture"))
                VITRINE_TEX(mat.thicknessTexture, textureRefFromValue(v.Get("thicknessTexture"), what + " thicknessTexture"))
        } else if (name == "VITRINE_materials_height") { // docs/gltf-extensions.md
            if (!v.Has("heightTexture")) return fail(what + ": VITRINE_materials_height has no heightTexture");
            VITRINE_TEX(mat.heightTexture, textureRefFromValue(v.Get("heightTexture"), what + " heightTexture"))
            mat.heightScaleMm = float(number(v, "scale", 0.0) * asset::kMetresToMm);
            mat.heightOffsetMm = float(number(v, "offset", 0.0) * asset::kMetresToMm);
        }
    }
#undef VITRINE_TEX
    auto finite = [](float x) { return std::isfinite(x); };
    if (!finite(mat.metallicFactor) || !finite(mat.roughnessFactor) || !finite(mat.specularFactor) || !finite(mat.ior) ||
        !finite(mat.glossinessFactor) || mat.ior < 1.0f)
        return fail(what + ": a factor is NaN, infinite or out of range");
    if (!finite(mat.diffuseTransmissionFactor) || mat.diffuseTransmissionFactor < 0.0f || mat.diffuseTransmissionFactor > 1.0f)
        return fail(what + ": diffuseTransmissionFactor must be in [0, 1]");
    if (!finite(mat.thicknessFactor) || mat.thicknessFactor < 0.0f || !(mat.attenuationDistanceMm > 0.0f))
        return fail(what + ": KHR_materials_volume needs thicknessFactor >= 0 and attenuationDistance > 0");
    if (!finite(mat.heightScaleMm) || !finite(mat.heightOffsetMm))
        return fail(what + ": VITRINE_materials_height scale or offset is NaN or infinite");
    scene.materials.push_back(std::move(mat));
    return {};
}

Result<void> Reader::readPrimitive(const tinygltf::Primitive& p, const std::string& what, asset::Mesh& mesh) {
    using namespace vitrine::gltf;
    constexpr int F = TINYGLTF_COMPONENT_TYPE_FLOAT, UB = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                  US = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, B = TINYGLTF_COMPONENT_TYPE_BYTE,
                  S = TINYGLTF_COMPONENT_TYPE_SHORT;
    if (p.mode == TINYGLTF_MODE_POINTS || p.mode == TINYGLTF_MODE_LINE || p.mode == TINYGLTF_MODE_LINE_LOOP ||
        p.mode == TINYGLTF_MODE_LINE_STRIP) {
        scene.warnings.push_back(file + ": " + what + ": point/line primitive skipped (only triangles are shaded)");
        return {};
    }
    if (p.mode != TINYGLTF_MODE_TRIANGLES && p.mode != TINYGLTF_MODE_TRIANGLE_STRIP && p.mode != TINYGLTF_MODE_TRIANGLE_FAN && p.mode != -1)
        return fail(what + ": unknown primitive mode " + std::to_string(p.mode));
    auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) return fail(what + ": has no POSITION attribute");
    asset::Primitive prim;
    auto positions = readFloats(model, pos->second, 3, {F}, options.maxVertices, budget, file + ": " + what + " POSITION");
    if (!positions) return positions.error();
    const size_t n = positions->size() / 3;
    prim.positions.resize(n);
    for (size_t i = 0; i < n; ++i)
        prim.positions[i] = glm::vec3((*positions)[3 * i], (*positions)[3 * i + 1], (*positions)[3 * i + 2]) * float(asset::kMetresToMm);

    auto attribute = [&](const char* name, int comps, std::initializer_list<int> types) -> Result<std::vector<float>> {
        auto it = p.attributes.find(name);
        if (it == p.attributes.end()) return std::vector<float>{};
        auto v = readFloats(model, it->second, comps, types, options.maxVertices, budget, file + ": " + what + " " + name);
        if (!v) return v.error();
        if (v->size() / comps != n)
            return fail(what + ": " + name + " has " + std::to_string(v->size() / comps) + " elements but POSITION has " + std::to_string(n));
        return v;
    };
    auto normals = attribute("NORMAL", 3, {F});
    if (!normals) return normals.error();
    for (size_t i = 0; i + 2 < normals->size(); i += 3) {
        glm::vec3 v((*normals)[i], (*normals)[i + 1], (*normals)[i + 2]);
        const float l = glm::length(v);
        prim.normals.push_back(l > 0 ? v / l : glm::vec3(0, 0, 1));
    }
    auto tangents = attribute("TANGENT", 4, {F});
    if (!tangents) return tangents.error();
    for (size_t i = 0; i + 3 < tangents->size(); i += 4)
        prim.tangents.emplace_back((*tangents)[i], (*tangents)[i + 1], (*tangents)[i + 2], (*tangents)[i + 3] < 0 ? -1.0f : 1.0f);
    for (int set = 0; set < 2; ++set) {
        const std::string name = "TEXCOORD_" + std::to_string(set);
        auto uv = attribute(name.c_str(), 2, {F, UB, US});
        if (!uv) return uv.error();
        auto& dst = set == 0 ? prim.uv0 : prim.uv1;
        for (size_t i = 0; i + 1 < uv->size(); i += 2) dst.emplace_back((*uv)[i], (*uv)[i + 1]);
    }
    if (auto it = p.attributes.find("COLOR_0"); it != p.attributes.end()) {
        // COLOR_0 is VEC3 or VEC4; an invalid index falls through to readFloats, which reports it.
        const bool known = it->second >= 0 && size_t(it->second) < model.accessors.size();
        const int comps = known && model.accessors[size_t(it->second)].type == TINYGLTF_TYPE_VEC3 ? 3 : 4;
        auto c = attribute("COLOR_0", comps, {F, UB, US});
        if (!c) return c.error();
        for (size_t i = 0; i + comps - 1 < c->size(); i += comps)
            prim.colors.emplace_back((*c)[i], (*c)[i + 1], (*c)[i + 2], comps == 4 ? (*c)[i + 3] : 1.0f);
    }
    (void)B, (void)S;

    std::vector<std::uint32_t> idx;
    if (p.indices >= 0) {
        auto r = readIndices(model, p.indices, options.maxVertices * 8, budget, file + ": " + what);
        if (!r) return r.error();
        idx = std::move(*r);
    } else {
        idx.resize(n);
        for (size_t i = 0; i < n; ++i) idx[i] = std::uint32_t(i);
    }
    for (size_t i = 0; i < idx.size(); ++i)
        if (idx[i] >= n)
            return fail(what + ": index " + std::to_string(i) + " is " + std::to_string(idx[i]) + ", but there are only " +
                        std::to_string(n) + " vertices");
    if (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP) { // glTF 2.0 §3.7.2.1: alternate winding
        for (size_t i = 2; i < idx.size(); ++i) {
            const bool odd = i % 2;
            prim.indices.insert(prim.indices.end(), {idx[i - 2], odd ? idx[i] : idx[i - 1], odd ? idx[i - 1] : idx[i]});
        }
    } else if (p.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        for (size_t i = 2; i < idx.size(); ++i) prim.indices.insert(prim.indices.end(), {idx[0], idx[i - 1], idx[i]});
    } else {
        if (idx.size() % 3) return fail(what + ": " + std::to_string(idx.size()) + " indices is not a multiple of 3");
        prim.indices = std::move(idx);
    }
    totalTriangles += prim.triangleCount();
    if (totalTriangles > options.maxTotalTriangles)
        return fail("more than " + std::to_string(options.maxTotalTriangles) + " triangles in all");
    if (p.material >= 0 && size_t(p.material) >= model.materials.size())
        return fail(what + ": material " + std::to_string(p.material) + " does not exist");
    prim.material = p.material;
    if (prim.normals.empty()) prim.normals = asset::computeVertexNormals(prim.positions, prim.indices);
    mesh.primitives.push_back(std::move(prim));
    return {};
}

Result<void> Reader::readNodes() {
    const size_t count = model.nodes.size();
    std::vector<int> parent(count, -1);
    for (size_t i = 0; i < count; ++i) {
        const auto& n = model.nodes[i];
        const std::string what = "node " + std::to_string(i);
        asset::Node node;
        node.name = n.name;
        if (n.mesh >= 0 && size_t(n.mesh) >= model.meshes.size()) return fail(what + ": mesh " + std::to_string(n.mesh) + " does not exist");
        if (n.camera >= 0 && size_t(n.camera) >= model.cameras.size())
            return fail(what + ": camera " + std::to_string(n.camera) + " does not exist");
        node.mesh = n.mesh;
        node.camera = n.camera;
        if (auto it = n.extensions.find("KHR_lights_punctual"); it != n.extensions.end()) {
            auto light = integer(it->second, "light", -1, -1, std::numeric_limits<int>::max(), what + ": KHR_lights_punctual");
            if (!light) return fail(light.message());
            if (*light < 0 || size_t(*light) >= model.lights.size())
                return fail(what + ": KHR_lights_punctual light " + std::to_string(*light) + " does not exist");
            node.light = *light;
        }
        for (int c : n.children) {
            if (c < 0 || size_t(c) >= count) return fail(what + ": child " + std::to_string(c) + " does not exist");
            if (parent[c] != -1 || size_t(c) == i) return fail(what + ": node " + std::to_string(c) + " has more than one parent");
            parent[c] = int(i);
        }
        node.children = n.children;
        // glTF 2.0 §3.5.3: matrix, or T * R * S. Translations are converted to mm, which for the whole
        // hierarchy is the same as scaling world space by 1000 (conjugation by a uniform scale).
        glm::mat4 m(1.0f);
        if (n.matrix.size() == 16) {
            for (int k = 0; k < 16; ++k) m[k / 4][k % 4] = float(n.matrix[k]);
        } else {
            glm::vec3 t(0.0f), s(1.0f);
            glm::quat r(1, 0, 0, 0);
            if (n.translation.size() == 3) t = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
            if (n.scale.size() == 3) s = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
            if (n.rotation.size() == 4) r = glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
            m = glm::translate(glm::mat4(1.0f), t) * glm::mat4_cast(glm::normalize(r)) * glm::scale(glm::mat4(1.0f), s);
        }
        m[3] = glm::vec4(glm::vec3(m[3]) * float(asset::kMetresToMm), m[3][3]);
        for (int k = 0; k < 16; ++k)
            if (!std::isfinite(m[k / 4][k % 4])) return fail(what + ": transform has NaN or infinite values");
        node.local = m;
        scene.nodes.push_back(std::move(node));
    }
    // Cycles: with at most one parent each, a cycle is a set of nodes none of which reaches a root.
    for (size_t i = 0; i < count; ++i) {
        size_t steps = 0;
        for (int k = int(i); k != -1; k = parent[k])
            if (++steps > count) return fail("node " + std::to_string(i) + " is part of a cycle in the node hierarchy");
    }
    int sceneIndex = model.defaultScene >= 0 ? model.defaultScene : (model.scenes.empty() ? -1 : 0);
    if (sceneIndex >= int(model.scenes.size())) return fail("default scene " + std::to_string(sceneIndex) + " does not exist");
    if (sceneIndex >= 0) {
        for (int r : model.scenes[sceneIndex].nodes) {
            if (r < 0 || size_t(r) >= count) return fail("scene " + std::to_string(sceneIndex) + ": node " + std::to_string(r) + " does not exist");
            if (parent[r] != -1) return fail("scene " + std::to_string(sceneIndex) + ": node " + std::to_string(r) + " is not a root");
            scene.roots.push_back(r);
        }
    } else {
        for (size_t i = 0; i < count; ++i)
            if (parent[i] == -1) scene.roots.push_back(int(i));
    }
    return {};
}

Result<asset::Scene> Reader::run(ImageCapture& images) {
    scene.sourcePath = file;
    static const std::set<std::string> kSupported = {
        "KHR_lights_punctual", "KHR_materials_specular", "KHR_materials_ior", "KHR_materials_pbrSpecularGlossiness",
        "KHR_materials_unlit", "KHR_texture_transform", "KHR_materials_diffuse_transmission", "KHR_materials_volume",
        "VITRINE_materials_height"};
    for (const auto& e : model.extensionsRequired)
        if (!kSupported.count(e)) return fail("required extension " + e + " is not supported");

    // Images and textures.
    for (size_t i = 0; i < model.images.size(); ++i) {
        const auto& im = model.images[i];
        const std::string what = "image " + std::to_string(i) + (im.uri.empty() || im.uri.rfind("data:", 0) == 0 ? "" : " '" + im.uri + "'");
        auto it = images.encoded.find(int(i));
        if (!options.loadImages) {
            scene.images.emplace_back();
            continue;
        }
        if (it == images.encoded.end()) return fail(what + ": could not be read (missing file or bufferView)");
        auto decoded = readImageFromMemory(it->second, file + ": " + what);
        if (!decoded) return decoded.error();
        scene.images.push_back(std::move(*decoded));
    }
    if (options.loadImages) loadKtx2Levels();
    // asset.extras.vitrine_deviation (docs/gltf-extensions.md); a malformed one is a warning, not an error.
    if (const auto& x = model.asset.extras; x.IsObject() && x.Has("vitrine_deviation")) {
        const auto& d = x.Get("vitrine_deviation");
        const auto& r = d.IsObject() ? d.Get("range_mm") : d;
        if (r.IsNumber() && std::isfinite(r.GetNumberAsDouble()) && r.GetNumberAsDouble() > 0) scene.deviationRangeMm = float(r.GetNumberAsDouble());
        else scene.warnings.push_back(file + ": asset.extras.vitrine_deviation has no positive range_mm; ignored");
    }
    for (const auto& s : model.samplers) {
        asset::Sampler out;
        out.magFilter = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ? asset::Filter::Nearest : asset::Filter::Linear;
        out.minFilter = (s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST || s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST ||
                         s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR)
                            ? asset::Filter::Nearest
                            : asset::Filter::Linear;
        out.mipmaps = s.minFilter != TINYGLTF_TEXTURE_FILTER_NEAREST && s.minFilter != TINYGLTF_TEXTURE_FILTER_LINEAR;
        auto wrap = [](int w) {
            return w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? asset::Wrap::ClampToEdge
                   : w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? asset::Wrap::MirroredRepeat
                                                                : asset::Wrap::Repeat;
        };
        out.wrapS = wrap(s.wrapS);
        out.wrapT = wrap(s.wrapT);
        scene.samplers.push_back(out);
    }
    for (size_t i = 0; i < model.textures.size(); ++i) {
        const auto& t = model.textures[i];
        if (t.source < 0 || size_t(t.source) >= model.images.size())
            return fail("texture " + std::to_string(i) + ": image " + std::to_string(t.source) + " does not exist");
        if (t.sampler >= 0 && size_t(t.sampler) >= model.samplers.size())
            return fail("texture " + std::to_string(i) + ": sampler " + std::to_string(t.sampler) + " does not exist");
        scene.textures.push_back({t.source, t.sampler});
    }
    for (size_t i = 0; i < model.materials.size(); ++i)
        if (auto r = readMaterial(model.materials[i], int(i)); !r) return r.error();

    for (size_t i = 0; i < model.meshes.size(); ++i) {
        asset::Mesh mesh;
        mesh.name = model.meshes[i].name;
        for (size_t k = 0; k < model.meshes[i].primitives.size(); ++k)
            if (auto r = readPrimitive(model.meshes[i].primitives[k], "mesh " + std::to_string(i) + " primitive " + std::to_string(k), mesh); !r)
                return r.error();
        scene.meshes.push_back(std::move(mesh));
    }
    // glTF 2.0 §3.7.2.1: without TANGENT, clients compute MikkTSpace from the normals and the normal
    // texture's UVs. Done here, splitting vertices where the frame differs per corner, so that every
    // consumer (renderer, baker) sees the frames the normal map was baked against.
    for (size_t i = 0; i < scene.meshes.size(); ++i)
        for (size_t k = 0; k < scene.meshes[i].primitives.size(); ++k) {
            auto& prim = scene.meshes[i].primitives[k];
            if (prim.material < 0 || !prim.tangents.empty()) continue;
            const auto& normalTex = scene.materials[size_t(prim.material)].normalTexture;
            if (!normalTex.valid()) continue;
            const int set = normalTex.transform.texCoord.value_or(normalTex.texCoord);
            if (!generateTangentsSplitting(prim, set))
                scene.warnings.push_back(file + ": mesh " + std::to_string(i) + " primitive " + std::to_string(k) +
                                         ": normal texture without TEXCOORD_" + std::to_string(set) + "; no tangents");
        }
    for (size_t i = 0; i < model.cameras.size(); ++i) {
        const auto& c = model.cameras[i];
        asset::Camera cam;
        cam.name = c.name;
        const float mm = float(asset::kMetresToMm);
        if (c.type == "orthographic") {
            cam.type = asset::Camera::Type::Orthographic;
            cam.xmag = float(c.orthographic.xmag) * mm;
            cam.ymag = float(c.orthographic.ymag) * mm;
            cam.znear = float(c.orthographic.znear) * mm;
            cam.zfar = float(c.orthographic.zfar) * mm;
            if (cam.xmag == 0 || cam.ymag == 0 || !(*cam.zfar > cam.znear) || cam.znear < 0)
                return fail("camera " + std::to_string(i) + ": orthographic xmag/ymag must be non-zero and zfar > znear >= 0");
        } else if (c.type == "perspective") {
            cam.yfov = float(c.perspective.yfov);
            cam.znear = float(c.perspective.znear) * mm;
            if (c.perspective.zfar > 0) cam.zfar = float(c.perspective.zfar) * mm;
            if (c.perspective.aspectRatio > 0) cam.aspectRatio = float(c.perspective.aspectRatio);
            if (!(cam.yfov > 0 && cam.yfov < 3.14159f) || !(cam.znear > 0) || (cam.zfar && !(*cam.zfar > cam.znear)))
                return fail("camera " + std::to_string(i) + ": perspective needs 0 < yfov < pi, znear > 0 and zfar > znear");
        } else {
            return fail("camera " + std::to_string(i) + ": unknown type '" + c.type + "'");
        }
        scene.cameras.push_back(cam);
    }
    for (size_t i = 0; i < model.lights.size(); ++i) {
        const auto& l = model.lights[i];
        asset::Light light;
        light.name = l.name;
        if (l.type == "directional") light.type = asset::Light::Type::Directional;
        else if (l.type == "point") light.type = asset::Light::Type::Point;
        else if (l.type == "spot") light.type = asset::Light::Type::Spot;
        else return fail("light " + std::to_string(i) + ": unknown type '" + l.type + "'");
        if (l.color.size() == 3) light.color = glm::vec3(l.color[0], l.color[1], l.color[2]);
        light.intensity = float(l.intensity);
        if (l.range > 0) light.range = float(l.range * asset::kMetresToMm);
        light.innerConeAngle = float(l.spot.innerConeAngle);
        light.outerConeAngle = float(l.spot.outerConeAngle);
        if (!std::isfinite(light.intensity) || light.intensity < 0 || (light.outerConeAngle <= light.innerConeAngle && light.type == asset::Light::Type::Spot))
            return fail("light " + std::to_string(i) + ": intensity must be >= 0 and outerConeAngle > innerConeAngle");
        scene.lights.push_back(light);
    }
    if (auto r = readNodes(); !r) return r.error();
    return std::move(scene);
}

} // namespace

Result<asset::Scene> readGltf(const fs::path& path, const GltfReadOptions& options) {
    const std::string file = path.string();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return makeError(file + ": no such file");
    const auto size = fs::file_size(path, ec);
    if (size == 0) return makeError(file + ": file is empty");
    if (size > options.maxFileBytes) return makeError(file + ": file is " + std::to_string(size) + " bytes, over the limit");

    const fs::path absolute = fs::absolute(path, ec);
    const fs::path root = ec ? fs::path() : fs::weakly_canonical(absolute.parent_path(), ec);
    if (ec || root.empty()) return makeError(file + ": cannot resolve the file's folder: " + ec.message());
    FsContext fsctx{root, options.maxFileBytes, options.maxExternalBytes, 0, {}};
    ImageCapture images;
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks({&fsFileExists, &fsExpand, &fsReadWholeFile, &fsWriteWholeFile, &fsctx});
    loader.SetImageLoader(&captureImage, &images);
    loader.SetPreserveImageChannels(true);

    tinygltf::Model model;
    images.model = &model;
    std::string err, warn;
    auto bytes = readFile(path, options.maxFileBytes);
    if (!bytes) return bytes.error();
    const auto* data = reinterpret_cast<const unsigned char*>(bytes->data());
    const bool isGlb = bytes->size() >= 4 && std::string(bytes->data(), 4) == "glTF";
    const std::string baseDir = fsctx.root.string();
    const bool ok = isGlb ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, unsigned(bytes->size()), baseDir)
                          : loader.LoadASCIIFromString(&model, &err, &warn, bytes->data(), unsigned(bytes->size()), baseDir);
    if (!fsctx.firstError.empty()) return makeError(file + ": " + fsctx.firstError);
    if (!images.firstError.empty()) return makeError(file + ": " + images.firstError);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        return makeError(file + ": not a valid glTF file: " + (err.empty() ? "parse error" : err));
    }
    // The accessors' budget, from the bytes the file really holds (glTF 2.0 §3.6: every accessor reads
    // a buffer; its declared counts are claims).
    gltf::DecodeBudget budget;
    size_t inputBytes = bytes->size();
    for (const auto& b : model.buffers) inputBytes += b.data.size();
    constexpr size_t kFloor = size_t(64) << 20;
    budget.maxBytes = options.maxDecodedBytes ? options.maxDecodedBytes
                                              : (inputBytes > (SIZE_MAX - kFloor) / 16 ? SIZE_MAX : 16 * inputBytes + kFloor);
    budget.rule = options.maxDecodedBytes ? "the reader's stated limit"
                                          : "16 x the " + std::to_string(inputBytes) + " bytes of the file and its buffers, plus 64 MiB";
    budget.maxZeroFilled = options.maxZeroFilledElements;
    Reader reader(model, options, file, std::move(budget));
    return reader.run(images);
}

} // namespace vitrine
