#pragma once
// A cube-map image (six layers, CUBE_COMPATIBLE, a CUBE view) uploaded from per-level faces.
#include "vitrine/image.h"
#include "vitrine/renderer/resources.h"

#include <array>
#include <vector>

namespace vitrine::render {

// levels[k][f]: level k of face f (Vulkan face order), square RGBA F32 of side max(1, side0 >> k).
// Stored as R16G16B16A16_SFLOAT, left in SHADER_READ_ONLY_OPTIMAL. Throws vk::VulkanError on a chain
// whose sizes do not halve (a programmer error: environment.cpp builds it).
vk::Image uploadCubeMap(vk::Context& ctx, const std::vector<std::array<ImageData, 6>>& levels);

} // namespace vitrine::render
