#pragma once
// Writes a minimal LinearRaw DNG (DNG 1.4 specification, PhotometricInterpretation 34892: demosaiced
// linear camera RGB), 16 bits per sample, white level 65535, identity colour matrix, so that tests can
// feed RAW input through LibRaw without shipping camera files. `rgb` is interleaved linear RGB in [0,1].
#include <filesystem>
#include <vector>

namespace vitrine::test {
bool writeLinearDng(const std::filesystem::path& path, int width, int height, const std::vector<float>& rgb);
} // namespace vitrine::test
