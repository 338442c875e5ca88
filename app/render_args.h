#pragma once
// The rendering options `vitrine render` and `vitrine view` share (--size --camera --light --env
// --env-intensity --env-rotation --tonemap --exposure --camera-exposure --msaa --format; render also
// --subsurface --parallax --anisotropy), parsed in
// one place (cmd_render.cpp) so that the same flags mean the same image in both.
#include "args.h"

#include "vitrine/renderer/render_settings.h"

namespace vitrine::app {

// Errors name the option and the bad value.
Result<render::RenderSettings> parseRenderSettings(const ParsedArgs& args);

} // namespace vitrine::app
