#pragma once
// Which lights cast shadows, their shadow map projections, and the depth array they render into (shared
// by the frame setup, the shadow pass and tests).
// Rule: up to gpu::kMaxShadowCasters lights cast, the brightest first by illuminance at the centre of the
// scene's bounds (directional: lux; point and spot: cd / d^2 with the glTF range window; both times the
// colour's luminance), as long as their layers fit in gpu::kMaxShadowLayers (a light that does not fit
// is skipped, a later one may still fit). Projections:
//  - directional: one orthographic layer around the scene's bounding sphere;
//  - spot: one perspective layer from its position spanning its outer cone (clamped to 170 degrees),
//    near and far planes bracketing the bounding sphere;
//  - point outside the bounding sphere: one perspective layer over the cone holding the sphere;
//  - point inside (or on) the bounding sphere: six perspective layers, a cube around the light (faces
//    +X, -X, +Y, -Y, +Z, -Z; slightly wider than 90 degrees so the PCF taps near a face's edge stay on
//    the face), near = far / 1000, far = distance to the centre + radius.
// A scene with empty bounds casts nothing.
// Units: world space in metres; bounds in mm (SceneFraming).
#include "vitrine/renderer/camera.h"
#include "vitrine/renderer/resources.h"

#include "../shaders/shared_types.h"

#include <vector>

namespace vitrine::render {

// Sets u.counts.y (the brightest caster's index into lights, -1 for none), u.counts.w (number of
// casters), u.shadows[] and u.shadowViewProj[]. `lights` are the first `n` lights of the frame.
void setupShadowCaster(gpu::FrameUniforms& u, const std::vector<gpu::GpuLight>& lights, size_t n, const SceneFraming& framing);

// Number of array layers the casters of `u` use (what the shadow pass renders).
int shadowLayersUsed(const gpu::FrameUniforms& u);

// The depth array of gpu::kMaxShadowLayers layers of kShadowMapSize^2 (`format`, sampled and
// depth-attachment usage): `array.view` is a 2D_ARRAY view over all layers (for sampling), `layers[k]`
// a 2D view of layer k (the shadow pass's attachment). Throws vk::VulkanError on allocation failure.
struct ShadowArray {
    vk::Image array;
    std::vector<vk::UniqueImageView> layers;
};
ShadowArray createShadowArray(vk::Context& ctx, VkFormat format);


} // namespace vitrine::render
