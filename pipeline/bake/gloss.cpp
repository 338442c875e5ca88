// Gloss from the normal variance a texel's footprint loses (Toksvig 2005, "Mipmapping Normal Maps", §2-3):
// unit normals whose mean has length L have an angular variance sigma^2 ≈ (1 - L) / L. Treating it as extra
// slope variance of the microfacet distribution, the GGX alpha widens as alpha'^2 = alpha^2 + sigma^2
// (the same composition as LEAN mapping, Olano & Baker 2010 §3, and Filament's specular anti-aliasing).
// Gloss and alpha are related by vitrine/material_math.h only: r = 1 - g, alpha = r^2.
#include "vitrine/material_math.h"
#include "vitrine/pipeline/bake/mips.h"

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::bake {

float alphaSqFromGloss(float gloss) {
    const float a = material::alphaFromRoughness(material::roughnessFromGloss(std::clamp(gloss, 0.0f, 1.0f)));
    return a * a;
}

float glossFromAlphaSq(float alphaSq) {
    const float alpha = std::sqrt(std::clamp(alphaSq, 0.0f, 1.0f));
    return std::clamp(material::glossFromRoughness(std::sqrt(alpha)), 0.0f, 1.0f); // alpha = r^2
}

float toksvigAlphaSq(float alphaSq, float meanLength) {
    const float len = std::clamp(meanLength, 1e-4f, 1.0f);
    return std::min(1.0f, alphaSq + (1.0f - len) / len);
}

float toksvigGloss(float gloss, float meanLength) {
    return glossFromAlphaSq(toksvigAlphaSq(alphaSqFromGloss(gloss), meanLength));
}

} // namespace vitrine::pipeline::bake
