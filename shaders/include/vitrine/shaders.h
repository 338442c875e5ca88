#pragma once
// SPIR-V of every shader in shaders/, compiled at build time and embedded (cmake/Shaders.cmake).
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace vitrine::shaders {
// "mesh.frag" -> its SPIR-V words; empty when there is no such shader.
std::span<const uint32_t> spirv(std::string_view name);
std::vector<std::string_view> names();
} // namespace vitrine::shaders
