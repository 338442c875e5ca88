#pragma once
// The pictures of a package (report.html, issue 7 "Evidence"): every model rendered headless from ONE
// camera, fixed from the master's bounds (not re-framed per model, so that renders of the master and of a
// derived model can be compared pixel by pixel), under the default studio lighting (a pi-lux key light and
// a uniform environment of radiance 0.25, whose uniform background the comparison masks out).
#include "vitrine/asset.h"
#include "vitrine/image.h"
#include "vitrine/renderer/render_settings.h"
#include "vitrine/result.h"

#include <filesystem>

namespace vitrine::app {

struct PictureCamera {
    glm::vec3 targetMm{0.0f};
    float distanceMm = 1.0f;
    float azimuthDeg = -35.0f, elevationDeg = 20.0f;
    int size = 768; // square, pixels
};

// Frames `bounds` (the master's) with the orbit camera's field of view and a 5 % margin.
PictureCamera pictureCameraFor(const asset::Bounds& bounds, int size);

enum class PictureStyle {
    Shaded,   // default studio lighting
    Colours,  // vertex colours as they are (deviation maps): uniform white environment, no key light
};

render::RenderSettings pictureSettings(const PictureCamera& camera, PictureStyle style);

// Reads `model` (mm for PLY/OBJ/STL through unitToMm; glTF in metres), renders it and writes `out` (PNG)
// atomically; also returns the image. Errors name the file; a validation-layer message is an error too.
Result<ImageData> renderPicture(const std::filesystem::path& model, const std::filesystem::path& out, const PictureCamera& camera,
                                PictureStyle style, double unitToMm = 1.0);
// The same for a scene in memory; `name` is used in messages.
Result<ImageData> renderPicture(const asset::Scene& scene, const std::string& name, const std::filesystem::path& out,
                                const PictureCamera& camera, PictureStyle style);

} // namespace vitrine::app
