// The CPU sampler of a base-colour texture (base_colour.h).
#include "vitrine/pipeline/master/base_colour.h"

#include "vitrine/colour.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

namespace vitrine::pipeline::master {
namespace {

// The exact IEC 61966-2-1 decoding of every 8- and 16-bit code value, computed once: the sampler reads four
// texels per lookup, millions of times in a bake, and a table of the exact curve costs no accuracy.
const std::vector<float>& decodeTable(PixelType t) {
    static const std::vector<float> u8 = [] {
        std::vector<float> v(256);
        for (size_t i = 0; i < v.size(); ++i) v[i] = float(colour::srgbDecode(double(i) / 255.0));
        return v;
    }();
    static const std::vector<float> u16 = [] {
        std::vector<float> v(65536);
        for (size_t i = 0; i < v.size(); ++i) v[i] = float(colour::srgbDecode(double(i) / 65535.0));
        return v;
    }();
    return t == PixelType::U8 ? u8 : u16;
}

// A texel index after the wrap mode (OpenGL 4.6 §8.14.2; glTF 2.0 §3.8.4.3): repeat is i mod n, mirrored repeat
// reflects every other copy, clamp-to-edge holds the border texel.
int wrapIndex(int i, int n, asset::Wrap w) {
    switch (w) {
    case asset::Wrap::ClampToEdge: return std::clamp(i, 0, n - 1);
    case asset::Wrap::MirroredRepeat: {
        const int period = 2 * n;
        int m = i % period;
        if (m < 0) m += period;
        return m < n ? m : period - 1 - m;
    }
    case asset::Wrap::Repeat: break;
    }
    const int m = i % n;
    return m < 0 ? m + n : m;
}

} // namespace

glm::vec4 baseColourFactor(const asset::Material& m) {
    return m.workflow == asset::Workflow::SpecularGlossiness ? m.diffuseFactor : m.baseColorFactor;
}

bool hasSampledBaseColourTexture(const asset::Scene& scene) {
    for (const asset::Mesh& mesh : scene.meshes)
        for (const asset::Primitive& p : mesh.primitives) {
            if (p.indices.empty() || p.material < 0 || size_t(p.material) >= scene.materials.size()) continue;
            const auto map = BaseColourMap::of(scene, scene.materials[size_t(p.material)]);
            if (map && (map->texCoord() == 1 ? p.uv1 : p.uv0).size() == p.positions.size()) return true;
        }
    return false;
}

std::optional<BaseColourMap> BaseColourMap::of(const asset::Scene& scene, const asset::Material& m) {
    const asset::TextureRef& ref = m.workflow == asset::Workflow::SpecularGlossiness ? m.diffuseTexture : m.baseColorTexture;
    if (!ref.valid() || size_t(ref.texture) >= scene.textures.size()) return std::nullopt;
    const asset::Texture& t = scene.textures[size_t(ref.texture)];
    if (t.image < 0 || size_t(t.image) >= scene.images.size() || scene.images[size_t(t.image)].empty()) return std::nullopt;
    BaseColourMap map;
    map.m_image = &scene.images[size_t(t.image)];
    if (t.sampler >= 0 && size_t(t.sampler) < scene.samplers.size()) map.m_sampler = scene.samplers[size_t(t.sampler)];
    map.m_transform = ref.transform.matrix();
    map.m_texCoord = ref.transform.texCoord.value_or(ref.texCoord); // KHR_texture_transform may override the set
    return map;
}

glm::vec4 BaseColourMap::texel(int x, int y) const {
    const ImageData& im = *m_image;
    const int c = im.channels;
    const size_t i = (size_t(y) * size_t(im.width) + size_t(x)) * size_t(c);
    glm::vec4 out(1.0f);
    // Grey images repeat their one channel; grey + alpha and RGBA carry alpha last. Alpha is linear.
    const int rgb[3] = {0, c >= 3 ? 1 : 0, c >= 3 ? 2 : 0};
    const bool hasAlpha = c == 2 || c == 4;
    if (im.type == PixelType::F32) {
        for (int k = 0; k < 3; ++k) std::memcpy(&out[k], im.bytes.data() + 4 * (i + size_t(rgb[k])), 4);
        if (hasAlpha) std::memcpy(&out.a, im.bytes.data() + 4 * (i + size_t(c - 1)), 4);
        return out;
    }
    const std::vector<float>& decode = decodeTable(im.type);
    auto code = [&](size_t at) -> unsigned {
        if (im.type == PixelType::U8) return im.bytes[at];
        std::uint16_t v;
        std::memcpy(&v, im.bytes.data() + 2 * at, 2);
        return v;
    };
    for (int k = 0; k < 3; ++k) out[k] = decode[code(i + size_t(rgb[k]))];
    if (hasAlpha) out.a = float(code(i + size_t(c - 1))) / (im.type == PixelType::U8 ? 255.0f : 65535.0f);
    return out;
}

glm::vec4 BaseColourMap::sample(glm::vec2 uv) const {
    const glm::vec2 st = glm::vec2(m_transform * glm::vec3(uv, 1.0f));
    const int w = m_image->width, h = m_image->height;
    // Texel centres at half-integers (glTF's uv (0,0) is the top-left corner of the top-left texel).
    const double x = double(st.x) * w - 0.5, y = double(st.y) * h - 0.5;
    if (!std::isfinite(x) || !std::isfinite(y)) return texel(0, 0);
    const double fx0 = std::floor(x), fy0 = std::floor(y);
    // Far outside [0,1] the index is reduced first so that it stays an int: by a whole number of periods
    // (2n covers repeat and mirrored repeat alike), or for clamp-to-edge to just outside the image.
    auto index = [](double f, int n, asset::Wrap mode) {
        return mode == asset::Wrap::ClampToEdge ? int(std::clamp(f, -1.0, double(n))) : int(std::fmod(f, 2.0 * n));
    };
    const int x0 = index(fx0, w, m_sampler.wrapS), y0 = index(fy0, h, m_sampler.wrapT);
    const float ax = float(x - fx0), ay = float(y - fy0);
    const int xa = wrapIndex(x0, w, m_sampler.wrapS), xb = wrapIndex(x0 + 1, w, m_sampler.wrapS);
    const int ya = wrapIndex(y0, h, m_sampler.wrapT), yb = wrapIndex(y0 + 1, h, m_sampler.wrapT);
    return (1.0f - ay) * ((1.0f - ax) * texel(xa, ya) + ax * texel(xb, ya)) + ay * ((1.0f - ax) * texel(xa, yb) + ax * texel(xb, yb));
}

} // namespace vitrine::pipeline::master
