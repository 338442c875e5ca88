#pragma once
// `vitrine process`: the whole production chain for one artefact as one library call (docs/architecture.md,
// "The flow"; issue 15 part 5). Two inputs:
//   a scan (one mesh file)     master -> derive -> bake -> pictures -> evidence -> report
//   photographs                the ColorChecker shot found (or given) -> calibration -> noise measured, CBM3D
//                              where it calls for it -> every photo corrected -> reconstruct (COLMAP, our MVS,
//                              fusion, markers: mm) -> the turntable cut away -> the scan chain above
// Everything is written into the one hidden staging folder of an OutputFolder (package/output_folder.h) and
// published atomically when complete: nothing Vitrine did not make is deleted or overwritten, and a folder
// holding any input is refused before any work.
//
// The pipeline has no Vulkan: the pictures and the evidence renders come from a PictureRenderer that the
// caller (app/pictures.cpp) implements with the renderer.
#include "vitrine/asset.h"
#include "vitrine/image.h"
#include "vitrine/pipeline/colour/calibrate.h"
#include "vitrine/pipeline/texture/projective.h"
#include "vitrine/pipeline/derive/derive.h"
#include "vitrine/pipeline/master/master.h"
#include "vitrine/pipeline/package/textured_lod.h"
#include "vitrine/pipeline/progress.h"
#include "vitrine/pipeline/reconstruct/run.h"
#include "vitrine/result.h"

#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace vitrine::pipeline::process {

// ---- Pictures: injected, because they need the renderer ----

// ONE camera for every picture of a package, fixed from the master's bounds (not re-framed per model), so
// that renders of the master and of a derived model compare pixel by pixel (issue 7, "Evidence").
struct PictureCamera {
    glm::vec3 targetMm{0.0f};
    float distanceMm = 1.0f;
    float azimuthDeg = -35.0f, elevationDeg = 20.0f;
    int size = 768; // square, pixels
};

enum class PictureStyle {
    Shaded,  // default studio lighting: a pi-lux key light and a uniform environment of radiance 0.25
    Colours, // vertex colours as they are (deviation maps): uniform white environment, no key light
};

// A photo's pinhole camera in COLMAP's conventions (x_cam = R x_world + t, +z forward, y down, pixel (0,0)
// the top-left corner of the top-left pixel; fx = fy), for renders compared with the photo pixel by pixel.
struct ViewCamera {
    int width = 0, height = 0;
    double fx = 0, fy = 0, cx = 0, cy = 0;
    glm::dmat3 R{1.0};
    glm::dvec3 t{0.0};
};
// The capture's lighting as the renderer takes it (texture::LightingEstimate in radiance units): a uniform
// environment of radiance `ambient` and one directional light of `keyLux` travelling along `keyTravel`.
struct CaptureLighting {
    float ambient = 1.0f, keyLux = 0.0f;
    glm::vec3 keyTravel{0.0f, -1.0f, 0.0f};
};

class PictureRenderer {
  public:
    // Renders `scene` from a photo's camera under the capture's lighting (no tone curve: calibrated sRGB)
    // at the photo's size, and writes `out`. Errors as render().
    virtual Result<ImageData> renderView(const asset::Scene& scene, const std::string& name, const std::filesystem::path& out,
                                         const ViewCamera& camera, const CaptureLighting& lighting) = 0;
    virtual ~PictureRenderer() = default;
    // The vertical field of view of the renderer's orbit camera (degrees), for the framing.
    virtual float orbitFovDeg() const = 0;
    // Renders `scene` (asset model, mm) headless from `camera` and writes `out` (PNG) atomically; returns the
    // image. `name` is used in messages. Errors name it; a validation-layer message is an error too.
    virtual Result<ImageData> render(const asset::Scene& scene, const std::string& name, const std::filesystem::path& out,
                                     const PictureCamera& camera, PictureStyle style) = 0;
};

// Frames `bounds` (the master's) with a vertical field of view of `yfovDeg` and a 5 % margin.
PictureCamera pictureCameraFor(const asset::Bounds& bounds, int size, float yfovDeg);

// ---- Inputs ----

// A mesh file by its extension (ply, obj, stl, glb, gltf; any case).
bool isMeshFile(const std::filesystem::path& path);
// A photograph by its extension: what the reconstruction reads (jpg, jpeg, png, tif, tiff, bmp, ppm).
bool isPhotoFile(const std::filesystem::path& path);

struct Inputs {
    enum class Kind { Scan, Photos } kind = Kind::Scan;
    std::filesystem::path scan;               // Kind::Scan
    std::vector<std::filesystem::path> photos; // Kind::Photos: the files, folders expanded (sorted by name)
};

// Decides what the positional arguments are, before anything is written: one mesh file -> a scan; image
// files and folders of images -> photos (a folder contributes its photo files, not its subfolders). Errors,
// one line naming the path: nothing given; a path that does not exist or is neither a file nor a folder; a
// file that is neither a mesh nor a photo; a mesh mixed with photos, or two meshes; a folder without photos;
// the same photo twice.
Result<Inputs> classifyInputs(std::span<const std::filesystem::path> args);

// ---- Settings ----

// When CBM3D runs on the photos (docs/denoise.md; issue 9). Auto: when the median over the photos of the
// chart-free noise estimate (Immerkaer 1996, denoise/noise.h) exceeds PhotoSettings::denoiseAboveSigma.
enum class DenoiseMode { Auto, On, Off };

struct PhotoSettings {
    std::optional<std::filesystem::path> chart; // --chart IMAGE: the calibration shot; else one is looked for
    colour::CalibrateSettings calibrate;        // reference set, fit; corners: detected
    DenoiseMode denoise = DenoiseMode::Auto;
    // 2.6 codes (8-bit) is the noise of one pixel at 1 CIEDE2000 unit at mid grey: at sRGB code 128,
    // L* = 53.4 moves 0.39 per code (IEC 61966-2-1 decode, then CIE 1976 L*), and ΔE00's S_L there is 1.03
    // (Sharma, Wu and Dalal 2005, eq. 10), so 2.6 codes ≈ 1.0 ΔE00, the just-noticeable difference. Below it
    // the noise is not visible per pixel, and the texture averages many pixels anyway.
    double denoiseAboveSigma = 2.6;
    int denoiseThreads = 0;                     // 0: TBB's default
    reconstruct::RunSettings reconstruct;
    // The marker frame puts the turntable in the plane y = 0 (reconstruct/markers.h): faces whose centroid is
    // below max(cutMinMm, cutPlaneRmsFactor x the markers' plane RMS) are cut away, so the master is the
    // artefact, not the artefact on its turntable (the same height that tells the object from the turntable
    // when the markers place the origin, docs/reconstruct.md "Markers" step 4). Only with a marker frame.
    // Islands left by the cut whose top stays under cutScrapFactor x that height are scraps of the turntable
    // that the stereo put a little above its plane (turntable_cut.cpp), and go too.
    bool cutTurntable = true;
    double cutMinMm = 2.0, cutPlaneRmsFactor = 3.0, cutScrapFactor = 3.0;
    // The diffuse maps and the master's vertex colours from the photos (pipeline/texture/projective.h), the
    // capture's shading divided out, instead of the scan's vertex colours (`--diffuse vertices`).
    bool projectColour = true;
    texture::ProjectSettings projection;
    // Every heldOutEvery-th photo (by name) is left out of the projection and compared with the textured
    // lightest level rendered from its camera (report.json "held_out"); 0: none. With fewer than 2 x this
    // many photos none is held out.
    int heldOutEvery = 8;
};

struct Settings {
    master::MasterSettings master;
    derive::DeriveSettings derive;       // default: mid, low and the quad-dominant level
    package::TexturedLodSettings bake;
    int pictureSize = 768;               // 0: no pictures and no evidence
    PhotoSettings photos;
    Settings();
};

// ---- Result ----

struct ProcessResult {
    std::filesystem::path out;           // the published package
    bool checksPassed = true;            // false: written, but a check failed (exit 1)
    std::vector<std::string> failedChecks; // one line each: which check and why
    std::vector<std::string> lines;      // the figures of each stage, for the operator (the CLI prints them)
    double seconds = 0;
};

// One line per step ("[3/9] reconstruction"), for the operator; may be empty.
using StepFn = std::function<void(int step, int steps, const std::string& what)>;
// A message for the operator while the run goes on (a warning: no chart found, the units check); may be empty.
using WarnFn = std::function<void(const std::string& message)>;

struct Callbacks {
    ProgressFn progress;
    StepFn step;
    WarnFn warn;
};

// Runs the chain on `inputs` into the package folder `out`. `renderer` may be null only when
// settings.pictureSize is 0. Errors (the CLI's exit 2, nothing written, an earlier package kept): every input
// and folder problem before any work (a folder holding an input, an input inside --out, a --chart image with
// no chart), then any stage's error, named by its file.
Result<ProcessResult> runProcess(const Inputs& inputs, const std::filesystem::path& out, const Settings& settings,
                                 PictureRenderer* renderer, const Callbacks& callbacks = {});

} // namespace vitrine::pipeline::process
