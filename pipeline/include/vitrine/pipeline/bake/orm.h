#pragma once
// glTF's packed occlusion / roughness / metalness texture, built from a bake's gloss and occlusion chains
// level by level, so that every level's roughness is that level's Toksvig-filtered gloss (docs/bake.md,
// step 8). glTF 2.0 §3.9.3 (occlusionTexture: R) and §3.9.2 (metallicRoughnessTexture: G roughness, B
// metalness) let both textureInfos name this one texture; the package stores each gloss and occlusion texel
// only here. Lossless: an 8-bit gloss g = k/255 becomes roughness 1 - g = (255 - k)/255 (vitrine/material_math.h).
#include "vitrine/image.h"

#include <vector>

namespace vitrine::pipeline::bake {

// RGBA8, linear: R occlusion, G roughness = 1 - gloss, B metalness 0, A 1. Both inputs R8 of one size.
ImageData ormLevel(const ImageData& gloss, const ImageData& occlusion);

// ormLevel of every level the two chains share, level 0 first.
std::vector<ImageData> ormChain(const std::vector<ImageData>& gloss, const std::vector<ImageData>& occlusion);

} // namespace vitrine::pipeline::bake
