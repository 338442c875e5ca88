#pragma once
// Mip chains of the baked maps (docs/bake.md, "Mips"), level 0 first, down to 1x1. Level i is
// max(1, w0 >> i) x max(1, h0 >> i); each texel of level i+1 is the box average of its 2x2 children in level
// i (for an odd size the last row or column is dropped, as the KTX2 level sizes require). Every function
// accepts any non-empty U8/U16 image of the stated channel count and returns an empty chain for anything
// else.
#include "vitrine/image.h"

#include <vector>

namespace vitrine::pipeline::bake {

// Toksvig 2005, "Mipmapping Normal Maps": a distribution of unit normals whose mean has length L has an
// angular variance sigma^2 = (1 - L) / L. That variance widens the GGX lobe: alpha'^2 = alpha^2 + sigma^2
// (slope variances add; alpha = r^2, r = 1 - g by vitrine/material_math.h). Returns the widened gloss.
// meanLength is clamped to [1e-4, 1]; the result to [0, 1].
float toksvigGloss(float gloss, float meanLength);
// The same in alpha^2 terms, for chains that accumulate: alpha'^2 = alphaSq + (1 - L) / L.
float toksvigAlphaSq(float alphaSq, float meanLength);
float alphaSqFromGloss(float gloss);
float glossFromAlphaSq(float alphaSq);

// sRGB-encoded RGBA (the diffuse map): decoded with IEC 61966-2-1 §5.3, averaged in linear light, encoded
// with §5.2; alpha averaged linearly. Black/white 0/255 averages to 188, not 128.
std::vector<ImageData> diffuseMipChain(const ImageData& level0);

// A linear map (height, occlusion): plain averages.
std::vector<ImageData> linearMipChain(const ImageData& level0);

// Normal map (RGB(A) n * 0.5 + 0.5) and gloss map (R) of the same size: each level's normal is the average of
// its children's unit normals, renormalised; the length L lost in that average is folded into the gloss of
// the same level by toksvigAlphaSq over the mean of the children's alpha^2 (law of total variance).
void normalGlossMipChains(const ImageData& normal0, const ImageData& gloss0, std::vector<ImageData>& normals,
                          std::vector<ImageData>& glosses);

} // namespace vitrine::pipeline::bake
