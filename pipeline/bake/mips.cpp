// Mip chains of the baked maps (docs/bake.md, "Mips"): each map filtered in the space where averaging is
// meaningful: diffuse in linear light (IEC 61966-2-1 §5.3 decode, average, §5.2 encode), normals as unit
// vectors averaged and renormalised with Toksvig's variance folded into the gloss of the same level,
// height and occlusion as plain linear values.
#include "vitrine/pipeline/bake/mips.h"
#include "bake_internal.h"
#include "vitrine/colour.h"

#include <cmath>

namespace vitrine::pipeline::bake {
namespace {

using detail::FloatImage;

bool usable(const ImageData& im, int minChannels) {
    return !im.empty() && im.channels >= minChannels && im.type != PixelType::F32 &&
           im.bytes.size() == im.sampleCount() * bytesPerSample(im.type);
}

FloatImage toFloat(const ImageData& im) {
    FloatImage f(im.width, im.height, im.channels);
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            for (int c = 0; c < im.channels; ++c)
                f.at(x, y)[c] = im.get(x, y, c);
    return f;
}

ImageData toImage(const FloatImage& f, PixelType type) {
    ImageData im(f.w, f.h, f.c, type);
    for (int y = 0; y < f.h; ++y)
        for (int x = 0; x < f.w; ++x)
            for (int c = 0; c < f.c; ++c)
                im.set(x, y, c, f.at(x, y)[c]);
    return im;
}

} // namespace

namespace detail {
FloatImage boxDownsample(const FloatImage& src) {
    FloatImage dst(std::max(1, src.w / 2), std::max(1, src.h / 2), src.c);
    for (int y = 0; y < dst.h; ++y)
        for (int x = 0; x < dst.w; ++x) {
            float* out = dst.at(x, y);
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    const float* in =
                        src.at(std::min(src.w - 1, 2 * x + dx), std::min(src.h - 1, 2 * y + dy));
                    for (int c = 0; c < src.c; ++c)
                        out[c] += 0.25f * in[c];
                }
        }
    return dst;
}
} // namespace detail

std::vector<ImageData> diffuseMipChain(const ImageData& level0) {
    if (!usable(level0, 3)) return {};
    FloatImage lin = toFloat(level0);
    for (size_t i = 0; i < lin.v.size(); ++i)
        if (int(i % size_t(lin.c)) < 3) lin.v[i] = float(colour::srgbDecode(lin.v[i]));
    std::vector<ImageData> chain{level0};
    while (lin.w > 1 || lin.h > 1) {
        lin = detail::boxDownsample(lin);
        FloatImage enc = lin;
        for (size_t i = 0; i < enc.v.size(); ++i)
            if (int(i % size_t(enc.c)) < 3) enc.v[i] = float(colour::srgbEncode(enc.v[i]));
        chain.push_back(toImage(enc, level0.type));
    }
    return chain;
}

std::vector<ImageData> linearMipChain(const ImageData& level0) {
    if (!usable(level0, 1)) return {};
    FloatImage f = toFloat(level0);
    std::vector<ImageData> chain{level0};
    while (f.w > 1 || f.h > 1) {
        f = detail::boxDownsample(f);
        chain.push_back(toImage(f, level0.type));
    }
    return chain;
}

void normalGlossMipChains(const ImageData& normal0, const ImageData& gloss0, std::vector<ImageData>& normals,
                          std::vector<ImageData>& glosses) {
    normals.clear();
    glosses.clear();
    if (!usable(normal0, 3) || !usable(gloss0, 1) || normal0.width != gloss0.width ||
        normal0.height != gloss0.height)
        return;
    // Unit normals (decoded n*2-1 and renormalised: 8-bit quantisation alone shortens them by up to ~0.7 %,
    // which Toksvig would read as variance) and alpha^2 per texel.
    FloatImage n(normal0.width, normal0.height, 3), a(normal0.width, normal0.height, 1);
    for (int y = 0; y < n.h; ++y)
        for (int x = 0; x < n.w; ++x) {
            glm::vec3 v(normal0.get(x, y, 0), normal0.get(x, y, 1), normal0.get(x, y, 2));
            v = v * 2.0f - 1.0f;
            const float l = glm::length(v);
            v = l > 1e-6f ? v / l : glm::vec3(0, 0, 1);
            n.at(x, y)[0] = v.x, n.at(x, y)[1] = v.y, n.at(x, y)[2] = v.z;
            a.at(x, y)[0] = alphaSqFromGloss(gloss0.get(x, y, 0));
        }
    normals.push_back(normal0);
    glosses.push_back(gloss0);
    while (n.w > 1 || n.h > 1) {
        FloatImage nn = detail::boxDownsample(n), aa = detail::boxDownsample(a);
        ImageData nImg(nn.w, nn.h, normal0.channels, normal0.type),
            gImg(nn.w, nn.h, gloss0.channels, gloss0.type);
        for (int y = 0; y < nn.h; ++y)
            for (int x = 0; x < nn.w; ++x) {
                float* v = nn.at(x, y);
                const float l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                const glm::vec3 u = l > 1e-6f ? glm::vec3(v[0], v[1], v[2]) / l : glm::vec3(0, 0, 1);
                v[0] = u.x, v[1] = u.y, v[2] = u.z;
                float& alphaSq = aa.at(x, y)[0];
                alphaSq = toksvigAlphaSq(alphaSq, l);
                for (int c = 0; c < 3; ++c)
                    nImg.set(x, y, c, u[c] * 0.5f + 0.5f);
                for (int c = 3; c < normal0.channels; ++c)
                    nImg.set(x, y, c, 1.0f);
                gImg.set(x, y, 0, glossFromAlphaSq(alphaSq));
                for (int c = 1; c < gloss0.channels; ++c)
                    gImg.set(x, y, c, 1.0f);
            }
        normals.push_back(std::move(nImg));
        glosses.push_back(std::move(gImg));
        n = std::move(nn);
        a = std::move(aa);
    }
}

} // namespace vitrine::pipeline::bake
