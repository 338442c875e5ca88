#pragma once
// Which light casts the one shadow map, and its projection (shared by the frame setup and tests).
// Rule: the brightest directional light (lux); without one, the brightest spot light (cd). A
// directional light gets an orthographic map around the scene's bounding sphere; a spot light a
// perspective map from its position spanning its outer cone (clamped to 170 degrees), near and far
// planes bracketing the bounding sphere. Without either, the brightest point light outside the
// bounding sphere casts, through a perspective map over the cone holding the sphere; a point light
// inside the sphere casts no shadow (that would need a cube map; see docs/notes/issue2-3.md).
// Units: world space in metres; bounds in mm (SceneFraming).
#include "vitrine/renderer/camera.h"

#include "../shaders/shared_types.h"

#include <vector>

namespace vitrine::render {

// Sets u.counts.y (the caster's index into lights, -1 for none), u.shadowViewProj, u.shadowParams and
// u.shadowLight. `lights` are the first `n` lights of the frame.
void setupShadowCaster(gpu::FrameUniforms& u, const std::vector<gpu::GpuLight>& lights, size_t n, const SceneFraming& framing);

} // namespace vitrine::render
