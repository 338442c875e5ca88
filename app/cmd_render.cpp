// `vitrine render MODEL --out FILE.png [...]`: offscreen render, no window, no display server.
#include "args.h"
#include "command.h"
#include "render_args.h"

#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/colour.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/renderer/scene_renderer.h"

#include <cstdio>

namespace vitrine::app {
namespace {

constexpr std::string_view kUsage = R"(usage: vitrine render MODEL --out FILE [options]

Renders MODEL (.glb .gltf .ply .obj .stl) offscreen with Vulkan (lavapipe when there is no GPU).

  --out FILE              output image (.png for png8/png16, .exr for exr); written atomically
  --size WxH              image size in pixels (default 1280x960)
  --camera gltf:N         the file's camera N
  --camera orbit:AZ,EL[,DIST]
                          orbit the model's centre: azimuth and elevation in degrees (0,0 looks from +Z
                          towards -Z), DIST in mm; without DIST the model is framed automatically
                          (default: the file's camera 0, else orbit:0,15)
  --light directional:DX,DY,DZ:LUX[:R,G,B|:KELVINK]
                          a directional light travelling along (DX,DY,DZ), illuminance in lux, and a
                          linear colour or a colour temperature such as 4000K (repeatable; added to the
                          file's KHR_lights_punctual lights)
  --env none|studio|uniform:R,G,B|FILE.hdr|FILE.exr
                          environment: black, the built-in neutral studio, a uniform radiance, or an
                          equirectangular map (diffuse from 9 SH coefficients, specular GGX-prefiltered)
  --env-intensity X       multiplies the environment (default 1)
  --env-rotation DEG      rotates the environment about +Y (default 0)
  --tonemap calibrated|neutral|aces
                          calibrated (default): exact IEC 61966-2-1 sRGB of clamp(2^EV * radiance), no
                          curve. neutral: Khronos PBR Neutral. aces: ACES filmic (Hill's fit)
  --exposure STOPS        output = 2^STOPS * radiance (default 0); with a camera, exposure compensation
  --camera-exposure N,T,ISO
                          a physical camera: f-number, shutter time in seconds (or 1/125), ISO;
                          output = 2^STOPS * L / (1.2 * 2^EV100), EV100 = log2(N^2/T) - log2(ISO/100)
  --msaa 4|1              multisample anti-aliasing of the scene pass (default 4 where the device has it)
  --format png8|png16|exr pixel format (default png8; exr is linear 2^STOPS * radiance, no tone curve)
  --subsurface on|off     screen-space subsurface scattering of translucent materials (default on)
  --parallax on|off       parallax occlusion mapping of height maps (default on)
  --anisotropy N          anisotropic texture filtering, 1..16 (1 = trilinear only; default 16)
  --units mm|cm|m         units of a PLY/OBJ/STL model (default mm; glTF is always metres)

Without any light in the file or on the command line and without --env, a default studio light is used:
a pi-lux key light from the camera's upper left and a uniform environment of radiance 0.25.
A white Lambertian surface lit head-on by pi lux has radiance 1 (value 255 in calibrated png8).

Exit codes: 0 written, 1 the Vulkan validation layer reported a message (when enabled), 2 bad input.
)";

Result<render::CameraSpec> parseCamera(const std::string& text) {
    render::CameraSpec c;
    if (text.rfind("gltf:", 0) == 0) {
        auto n = parseInt(text.substr(5), "--camera gltf:N");
        if (!n) return n.error();
        if (*n < 0) return makeError("--camera gltf:N: N must be >= 0");
        c.kind = render::CameraSpec::Kind::Gltf;
        c.gltfIndex = *n;
        return c;
    }
    if (text.rfind("orbit:", 0) == 0) {
        auto v = parseNumberList(text.substr(6), "--camera orbit:AZ,EL[,DIST]");
        if (!v) return v.error();
        if (v->size() < 2 || v->size() > 3) return makeError("--camera orbit:AZ,EL[,DIST] takes 2 or 3 numbers, got '" + text + "'");
        c.kind = render::CameraSpec::Kind::Orbit;
        c.azimuthDeg = float((*v)[0]);
        c.elevationDeg = float((*v)[1]);
        if ((*v)[1] < -90 || (*v)[1] > 90) return makeError("--camera orbit: elevation must be within [-90, 90] degrees");
        if (v->size() == 3) {
            if ((*v)[2] <= 0) return makeError("--camera orbit: DIST must be > 0 mm");
            c.distanceMm = float((*v)[2]);
        }
        return c;
    }
    return makeError("--camera: expected gltf:N or orbit:AZ,EL[,DIST], got '" + text + "'");
}

Result<render::DirectionalLightSpec> parseLight(const std::string& text) {
    const auto parts = split(text, ':');
    if (parts.size() < 3 || parts.size() > 4 || parts[0] != "directional")
        return makeError("--light: expected directional:DX,DY,DZ:LUX[:R,G,B], got '" + text + "'");
    auto d = parseNumberList(parts[1], "--light direction", 3);
    if (!d) return d.error();
    auto lux = parseNumber(parts[2], "--light illuminance");
    if (!lux) return lux.error();
    render::DirectionalLightSpec l;
    l.direction = glm::vec3(float((*d)[0]), float((*d)[1]), float((*d)[2]));
    if (glm::length(l.direction) < 1e-9f) return makeError("--light: the direction must not be zero");
    if (*lux < 0) return makeError("--light: illuminance must be >= 0 lux");
    l.lux = float(*lux);
    if (parts.size() == 4 && !parts[3].empty() && (parts[3].back() == 'K' || parts[3].back() == 'k')) {
        auto k = parseNumber(parts[3].substr(0, parts[3].size() - 1), "--light colour temperature");
        if (!k) return k.error();
        if (*k < 1000 || *k > 40000) return makeError("--light: colour temperature must be within 1000K..40000K");
        const auto rgb = colour::cctToLinearSrgb(*k);
        l.color = glm::vec3(float(rgb[0]), float(rgb[1]), float(rgb[2]));
    } else if (parts.size() == 4) {
        auto c = parseNumberList(parts[3], "--light colour", 3);
        if (!c) return c.error();
        for (double x : *c)
            if (x < 0) return makeError("--light: colour components must be >= 0");
        l.color = glm::vec3(float((*c)[0]), float((*c)[1]), float((*c)[2]));
    }
    return l;
}

Result<render::RenderSettings> parseSettings(const ParsedArgs& a) {
    render::RenderSettings s;
    if (auto size = a.get("--size")) {
        const auto wh = split(*size, 'x');
        if (wh.size() != 2) return makeError("--size: expected WxH, got '" + *size + "'");
        auto w = parseInt(wh[0], "--size width");
        auto h = parseInt(wh[1], "--size height");
        if (!w) return w.error();
        if (!h) return h.error();
        if (*w < 1 || *h < 1 || *w > render::kMaxRenderSide || *h > render::kMaxRenderSide)
            return makeError("--size: each side must be within 1.." + std::to_string(render::kMaxRenderSide));
        s.width = *w;
        s.height = *h;
    }
    if (auto c = a.get("--camera")) {
        auto cam = parseCamera(*c);
        if (!cam) return cam.error();
        s.camera = *cam;
    }
    for (const auto& l : a.all("--light")) {
        auto light = parseLight(l);
        if (!light) return light.error();
        s.lights.push_back(*light);
    }
    if (auto e = a.get("--env")) {
        if (*e == "none") s.environment.kind = render::EnvironmentSpec::Kind::None;
        else if (*e == "studio") s.environment.kind = render::EnvironmentSpec::Kind::Studio;
        else if (e->rfind("uniform:", 0) == 0) {
            auto rgb = parseNumberList(e->substr(8), "--env uniform:R,G,B", 3);
            if (!rgb) return rgb.error();
            for (double x : *rgb)
                if (x < 0) return makeError("--env uniform: radiance must be >= 0");
            s.environment.kind = render::EnvironmentSpec::Kind::Uniform;
            s.environment.radiance = glm::vec3(float((*rgb)[0]), float((*rgb)[1]), float((*rgb)[2]));
        } else {
            s.environment.kind = render::EnvironmentSpec::Kind::Map;
            s.environment.file = *e;
        }
    }
    if (auto v = a.get("--env-intensity")) {
        auto x = parseNumber(*v, "--env-intensity");
        if (!x) return x.error();
        if (*x < 0) return makeError("--env-intensity must be >= 0");
        s.environment.intensity = float(*x);
    }
    if (auto v = a.get("--env-rotation")) {
        auto x = parseNumber(*v, "--env-rotation");
        if (!x) return x.error();
        s.environment.rotationDeg = float(*x);
    }
    if (auto t = a.get("--tonemap")) {
        if (*t == "calibrated") s.toneMapping = render::ToneMapping::Calibrated;
        else if (*t == "neutral") s.toneMapping = render::ToneMapping::Neutral;
        else if (*t == "aces") s.toneMapping = render::ToneMapping::Aces;
        else return makeError("--tonemap: expected calibrated, neutral or aces, got '" + *t + "'");
    }
    if (auto v = a.get("--exposure")) {
        auto x = parseNumber(*v, "--exposure");
        if (!x) return x.error();
        if (*x < -30 || *x > 30) return makeError("--exposure must be within [-30, 30] stops");
        s.exposureStops = float(*x);
    }
    if (auto c = a.get("--camera-exposure")) {
        const auto f = split(*c, ',');
        if (f.size() != 3) return makeError("--camera-exposure: expected N,T,ISO (e.g. 8,1/125,100), got '" + *c + "'");
        render::PhysicalCamera cam;
        auto n = parseNumber(f[0], "--camera-exposure f-number");
        if (!n) return n.error();
        double t = 0;
        if (f[1].rfind("1/", 0) == 0) {
            auto d = parseNumber(f[1].substr(2), "--camera-exposure shutter");
            if (!d) return d.error();
            t = *d > 0 ? 1.0 / *d : 0;
        } else {
            auto d = parseNumber(f[1], "--camera-exposure shutter");
            if (!d) return d.error();
            t = *d;
        }
        auto iso = parseNumber(f[2], "--camera-exposure ISO");
        if (!iso) return iso.error();
        if (*n <= 0 || t <= 0 || *iso <= 0) return makeError("--camera-exposure: f-number, shutter and ISO must be > 0");
        cam.aperture = float(*n);
        cam.shutterSeconds = float(t);
        cam.iso = float(*iso);
        s.physicalCamera = cam;
    }
    if (auto m = a.get("--msaa")) {
        if (*m != "1" && *m != "4") return makeError("--msaa: expected 1 or 4, got '" + *m + "'");
        s.msaa = *m == "4";
    }
    auto onOff = [&](const char* name, bool& field) -> Result<void> {
        if (auto v = a.get(name)) {
            if (*v != "on" && *v != "off") return makeError(std::string(name) + ": expected on or off, got '" + *v + "'");
            field = *v == "on";
        }
        return {};
    };
    if (auto r = onOff("--subsurface", s.subsurface); !r) return r.error();
    if (auto r = onOff("--parallax", s.parallax); !r) return r.error();
    if (auto v = a.get("--anisotropy")) {
        auto n = parseNumber(*v, "--anisotropy");
        if (!n) return n.error();
        if (*n < 1 || *n > 16) return makeError("--anisotropy must be within 1..16, got '" + *v + "'");
        s.maxAnisotropy = float(*n);
    }
    if (auto f = a.get("--format")) {
        if (*f == "png8") s.format = render::OutputFormat::Png8;
        else if (*f == "png16") s.format = render::OutputFormat::Png16;
        else if (*f == "exr") s.format = render::OutputFormat::Exr;
        else return makeError("--format: expected png8, png16 or exr, got '" + *f + "'");
    }
    return s;
}

int run(std::span<const std::string> args) {
    static const OptionSpec spec[] = {{"--out"},      {"--size"},          {"--camera"},        {"--light", true, true},
                                      {"--env"},      {"--env-intensity"}, {"--env-rotation"},  {"--tonemap"},
                                      {"--exposure"}, {"--format"},        {"--units"}, {"--camera-exposure"}, {"--msaa"},
                                      {"--subsurface"}, {"--parallax"}, {"--anisotropy"}};
    auto parsed = parseArgs(args, spec);
    if (!parsed) {
        std::fprintf(stderr, "vitrine render: %s (see vitrine render --help)\n", parsed.message().c_str());
        return kExitUsage;
    }
    const ParsedArgs& a = *parsed;
    if (a.positional.size() != 1 || !a.has("--out")) {
        std::fprintf(stderr, "vitrine render: expected one MODEL and --out FILE (see vitrine render --help)\n");
        return kExitUsage;
    }
    auto settings = parseSettings(a);
    if (!settings) {
        std::fprintf(stderr, "vitrine render: %s\n", settings.message().c_str());
        return kExitUsage;
    }
    const std::filesystem::path out = *a.get("--out");
    const std::filesystem::path model = a.positional[0];
    if (auto c = pipeline::package::checkOutputFile(out, std::span(&model, 1), "vitrine render"); !c) {
        std::fprintf(stderr, "%s\n", c.message().c_str());
        return kExitUsage;
    }
    const std::string ext = out.extension().string();
    const bool wantsExr = settings->format == render::OutputFormat::Exr;
    if ((wantsExr && ext != ".exr") || (!wantsExr && ext != ".png")) {
        std::fprintf(stderr, "vitrine render: --out %s: the extension must be %s for --format %s\n", out.string().c_str(),
                     wantsExr ? ".exr" : ".png", wantsExr ? "exr" : (settings->format == render::OutputFormat::Png16 ? "png16" : "png8"));
        return kExitUsage;
    }
    MeshReadOptions readOptions;
    if (auto u = a.get("--units")) {
        auto mm = unitToMm(*u);
        if (!mm) {
            std::fprintf(stderr, "vitrine render: --units: %s\n", mm.message().c_str());
            return kExitUsage;
        }
        readOptions.unitToMm = *mm;
    }
    auto scene = readScene(a.positional[0], readOptions);
    if (!scene) {
        std::fprintf(stderr, "vitrine render: %s\n", scene.message().c_str());
        return kExitUsage;
    }
    for (const auto& w : scene->warnings) std::fprintf(stderr, "vitrine render: warning: %s\n", w.c_str());
    int validation = 0;
    std::string device;
    auto image = render::renderOffscreen(*scene, *settings, &validation, &device);
    if (!image) {
        std::fprintf(stderr, "vitrine render: %s\n", image.message().c_str());
        return kExitUsage;
    }
    if (auto w = writeImage(out, *image); !w) {
        std::fprintf(stderr, "vitrine render: %s\n", w.message().c_str());
        return kExitUsage;
    }
    std::printf("rendered %s (%dx%d) on %s\n", out.string().c_str(), image->width, image->height, device.c_str());
    if (validation > 0) {
        std::fprintf(stderr, "vitrine render: the Vulkan validation layer reported %d message(s)\n", validation);
        return kExitCheckFailed;
    }
    return kExitOk;
}

} // namespace

Result<render::RenderSettings> parseRenderSettings(const ParsedArgs& args) { return parseSettings(args); }

namespace {
const Registrar kRegistrar({"render", "render a model offscreen to PNG or EXR (no window)", kUsage, &run});

} // namespace
} // namespace vitrine::app
