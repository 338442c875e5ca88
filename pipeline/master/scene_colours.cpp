// Vertex colours of a scene's primitive from its material (tri_mesh.h, primitiveColours).
#include "vitrine/colour.h"
#include "vitrine/pipeline/master/tri_mesh.h"

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::master {
namespace {

float wrapCoord(float t, asset::Wrap w) {
    switch (w) {
    case asset::Wrap::ClampToEdge: return std::clamp(t, 0.0f, 1.0f);
    case asset::Wrap::MirroredRepeat: {
        const float f = t - 2.0f * std::floor(t / 2.0f);
        return f > 1.0f ? 2.0f - f : f;
    }
    default: return t - std::floor(t);
    }
}

// Bilinear sample of a base colour image at a glTF UV (top-left origin), decoded to linear light: the
// image is sRGB-encoded (glTF 2.0 §3.9.2), so each texel is decoded before the interpolation.
glm::vec4 sampleLinear(const ImageData& im, const asset::Sampler& s, glm::vec2 uv) {
    const float u = wrapCoord(uv.x, s.wrapS) * float(im.width) - 0.5f, v = wrapCoord(uv.y, s.wrapT) * float(im.height) - 0.5f;
    const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
    const float fx = u - float(x0), fy = v - float(y0);
    auto texel = [&](int x, int y) {
        x = std::clamp(x, 0, im.width - 1), y = std::clamp(y, 0, im.height - 1);
        glm::vec4 c(1.0f);
        const bool encoded = im.type != PixelType::F32;
        for (int k = 0; k < 3; ++k) {
            const float e = im.get(x, y, std::min(k, im.channels - 1)); // grey images repeat their channel
            c[k] = encoded ? float(colour::srgbDecode(double(e))) : e;
        }
        if (im.channels == 4 || im.channels == 2) c.a = im.get(x, y, im.channels - 1);
        return c;
    };
    return (1 - fy) * ((1 - fx) * texel(x0, y0) + fx * texel(x0 + 1, y0)) + fy * ((1 - fx) * texel(x0, y0 + 1) + fx * texel(x0 + 1, y0 + 1));
}

} // namespace

std::vector<glm::vec4> primitiveColours(const asset::Scene& scene, const asset::Primitive& p) {
    const size_t n = p.positions.size();
    const asset::Material* m = p.material >= 0 && size_t(p.material) < scene.materials.size() ? &scene.materials[size_t(p.material)] : nullptr;
    const bool specGloss = m && m->workflow == asset::Workflow::SpecularGlossiness;
    const asset::TextureRef* ref = m ? (specGloss ? &m->diffuseTexture : &m->baseColorTexture) : nullptr;
    const bool hasColours = p.colors.size() == n;
    const bool textured = ref && ref->valid() && size_t(ref->texture) < scene.textures.size() &&
                          scene.textures[size_t(ref->texture)].image >= 0 && size_t(scene.textures[size_t(ref->texture)].image) < scene.images.size();
    const int set = textured ? ref->transform.texCoord.value_or(ref->texCoord) : 0;
    const std::vector<glm::vec2>& uvs = set == 1 ? p.uv1 : p.uv0;
    const bool sampled = textured && uvs.size() == n;
    if (!hasColours && !sampled) return {};
    // Without a material the vertex colours are the scan's own (PLY, OBJ and STL colours): taken as they are.
    const glm::vec4 factor = m ? (specGloss ? m->diffuseFactor : m->baseColorFactor) : glm::vec4(1.0f);
    std::vector<glm::vec4> out(n, factor);
    if (hasColours)
        for (size_t i = 0; i < n; ++i) out[i] *= p.colors[i];
    if (sampled) {
        const asset::Texture& t = scene.textures[size_t(ref->texture)];
        const asset::Sampler sampler = t.sampler >= 0 && size_t(t.sampler) < scene.samplers.size() ? scene.samplers[size_t(t.sampler)] : asset::Sampler{};
        const glm::mat3 xf = ref->transform.matrix();
        const ImageData& im = scene.images[size_t(t.image)];
        for (size_t i = 0; i < n; ++i) out[i] *= sampleLinear(im, sampler, glm::vec2(xf * glm::vec3(uvs[i], 1.0f)));
    }
    return out;
}

} // namespace vitrine::pipeline::master
