#pragma once
// A plain 2D image: interleaved channels, rows top to bottom, one of three sample types.
// What the samples mean (sRGB-encoded or linear) is the caller's contract; ImageData stores numbers.
#include "vitrine/result.h"

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace vitrine {

enum class PixelType { U8, U16, F32 };

inline size_t bytesPerSample(PixelType t) { return t == PixelType::U8 ? 1 : t == PixelType::U16 ? 2 : 4; }

struct ImageData {
    int width = 0;
    int height = 0;
    int channels = 0;
    PixelType type = PixelType::U8;
    std::vector<std::uint8_t> bytes; // width * height * channels * bytesPerSample(type)

    ImageData() = default;
    ImageData(int w, int h, int c, PixelType t)
        : width(w), height(h), channels(c), type(t), bytes(size_t(w) * h * c * bytesPerSample(t)) {}

    bool empty() const { return width <= 0 || height <= 0; }
    size_t sampleCount() const { return size_t(width) * height * channels; }
    // Sample as a float: U8/U16 normalised to [0,1], F32 as stored.
    float get(int x, int y, int c) const;
    void set(int x, int y, int c, float v); // U8/U16: clamps to [0,1] and rounds to nearest
};

// Largest image accepted by any reader (per side).
inline constexpr int kMaxImageSide = 32768;

// The pixel limit every image reader checks on the header, before it allocates anything, so that a
// corrupt or hostile header cannot ask for gigabytes (a 32768^2 x 16-channel float header is 68 GB).
// One process-wide setting shared by readImage, readImageFromMemory (glTF textures), the KTX2 reader
// and the colour stage's camera reader; `--max-megapixels N` (every vitrine command, app/main.cpp)
// sets it. The default, 16384 x 16384 = 268435456 pixels (268 megapixels), is the largest texture the
// bake stage writes and above any camera's photographs.
inline constexpr size_t kDefaultMaxImagePixels = size_t(16384) * 16384;
void setMaxImagePixels(size_t pixels);
size_t maxImagePixels();
// Accepts a header of width x height x channels samples of `sampleBytes` each, or says why not, naming
// `name`: sides 1..kMaxImageSide, 1..16 channels, at most maxImagePixels() pixels, and at most
// maxImagePixels() x 16 decoded bytes (four float channels a pixel), which bounds what one image costs.
Result<void> checkImageSize(const std::string& name, long long width, long long height, long long channels,
                            size_t sampleBytes);

// Reads PNG, JPEG, TIFF, EXR, HDR, ... through OpenImageIO. Keeps 8/16-bit integer images as they are,
// everything else becomes F32. Errors name the file and the problem.
Result<ImageData> readImage(const std::filesystem::path& path);
// The same for an image held in memory (glTF embedded images); `name` is used in messages.
Result<ImageData> readImageFromMemory(std::span<const std::uint8_t> bytes, const std::string& name);

// Writes by extension (.png, .exr, .tif, ...) to a temporary name beside `path`, then renames it,
// so that a failed or killed write never leaves a partial file under the final name.
Result<void> writeImage(const std::filesystem::path& path, const ImageData& image);

} // namespace vitrine
