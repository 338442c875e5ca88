#pragma once
// Low-discrepancy sample sequences shared by the baker's and the texturing's occlusion rays and the
// renderer's environment prefiltering.
#include <cstdint>

namespace vitrine {

// Van der Corput radical inverse in base 2, the second coordinate of a Hammersley point set (Pharr, Jakob &
// Humphreys, PBRT 3 §7.4.1): the bits of i mirrored about the binary point, in [0, 1).
inline float radicalInverse2(std::uint32_t i) {
    i = (i << 16u) | (i >> 16u);
    i = ((i & 0x55555555u) << 1u) | ((i & 0xAAAAAAAAu) >> 1u);
    i = ((i & 0x33333333u) << 2u) | ((i & 0xCCCCCCCCu) >> 2u);
    i = ((i & 0x0F0F0F0Fu) << 4u) | ((i & 0xF0F0F0F0u) >> 4u);
    i = ((i & 0x00FF00FFu) << 8u) | ((i & 0xFF00FF00u) >> 8u);
    return float(i) * 2.3283064365386963e-10f;
}

} // namespace vitrine
