// The package's one camera (process.h, PictureCamera).
#include "vitrine/pipeline/process/process.h"

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::process {

PictureCamera pictureCameraFor(const asset::Bounds& bounds, int size, float yfovDeg) {
    PictureCamera c;
    c.size = size;
    c.targetMm = bounds.center();
    // The bounding sphere fills the vertical field of view, with a 5 % margin.
    const float radius = std::max(0.5f * bounds.diagonal(), 1e-3f);
    c.distanceMm = 1.05f * radius / std::sin(0.5f * glm::radians(yfovDeg));
    return c;
}

} // namespace vitrine::pipeline::process
