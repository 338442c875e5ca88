#pragma once
// Camera-linear input for the colour stage (issue 8, "Input"): TIFF/PNG/JPEG (8 or 16 bit) through
// OpenImageIO, RAW/DNG through LibRaw developed linearly. Every reader produces a LinearImage: RGB
// proportional to the sensor's (or the file's linearised) response, nominal white at 1.0.
#include "vitrine/colour.h"
#include "vitrine/result.h"

#include <filesystem>
#include <string>
#include <vector>

namespace vitrine::pipeline::colour {

// Interleaved float RGB, rows top to bottom; 3 floats per pixel. Owns its pixels.
struct LinearImage {
    int width = 0;
    int height = 0;
    std::vector<float> rgb; // width * height * 3

    LinearImage() = default;
    LinearImage(int w, int h) : width(w), height(h), rgb(size_t(w) * h * 3, 0.0f) {}
    bool empty() const { return width <= 0 || height <= 0; }
    float* pixel(int x, int y) { return rgb.data() + (size_t(y) * width + x) * 3; }
    const float* pixel(int x, int y) const { return rgb.data() + (size_t(y) * width + x) * 3; }
};

// How integer files are turned into linear values. Auto: 8/16-bit files are sRGB-encoded unless the
// file says it is linear (OIIO's "oiio:ColorSpace" = "Linear"), float files are linear.
enum class InputEncoding { Auto, Srgb, Linear };
Result<InputEncoding> parseInputEncoding(const std::string& name); // "auto" | "srgb" | "linear"
std::string inputEncodingName(InputEncoding e);

struct InputSettings {
    InputEncoding encoding = InputEncoding::Auto; // ignored for RAW files (always linear)
};

struct CameraImage {
    LinearImage image;
    std::string decoder;     // "libraw" or "openimageio"
    InputEncoding encoding;  // the encoding that was undone (Linear for RAW)
};

// True for the RAW/DNG extensions LibRaw is used for (.dng .cr2 .cr3 .nef .arw .raf .orf .rw2 .pef ...).
bool isRawFile(const std::filesystem::path& path);

// Reads any supported file into camera-linear RGB. Grey images are replicated to RGB, alpha is
// dropped. RAW/DNG: LibRaw with the camera's raw colour (output_color = 0: no camera matrix or
// profile), unit channel multipliers (no camera white balance), no auto-brightness, gamma 1, no
// denoise, no highlight recovery, 16-bit. Values stay proportional to the raw data (LibRaw scales
// them by one constant to fill 16 bits).
// Errors name the file: missing, unreadable, corrupt, absurd size, NaN/Inf samples.
Result<CameraImage> readCameraImage(const std::filesystem::path& path, const InputSettings& settings = {});

} // namespace vitrine::pipeline::colour
