// `vitrine denoise IMAGES... --out DIR [--sigma auto|S] [--profile auto|low|medium|high]`: CBM3D.
#include "args.h"
#include "command.h"

#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/pipeline/colour/camera_image.h"
#include "vitrine/pipeline/denoise/cbm3d.h"
#include "vitrine/pipeline/denoise/noise.h"
#include "vitrine/pipeline/denoise/tiff_output.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>

namespace vitrine::app {
namespace {

constexpr std::string_view kUsage = R"(usage: vitrine denoise IMAGES... --out DIR [options]

Denoises each image with CBM3D (Dabov et al. 2007; parameters of Lebrun 2012, IPOL) and writes
DIR/<name>.tif, 16 bits per channel, atomically. Run it on the camera's RGB before colour correction
(RAW -> denoise -> colour correction). Grey, grey+alpha, RGB and RGBA inputs; alpha is copied.
RAW/DNG files (.dng .cr2 .nef .arw ...) are developed linearly first, exactly as `vitrine color` reads
them (LibRaw: camera RGB, no white balance, no auto-brightness, gamma 1, no denoise); their output TIFF
holds that linear camera RGB, so correct it with `vitrine color apply --encoding linear`.

  --out DIR               output folder (created if missing)
  --sigma auto|S          noise sigma in 8-bit units (0..255 scale, whatever the file's bit depth);
                          auto (default): Immerkaer's estimate from each image
  --profile auto|low|medium|high
                          parameter profile (docs/denoise.md); auto (default) picks it from the SNR,
                          20 log10(255 / sigma): >= 28 dB low, > 16.1 dB medium, else high
  --noise-report FILE.json
                          a report of `vitrine noise` (a chart shot of the same session): with a
                          chart, sigma auto takes its sigma_chart and profile auto its SNR_BW (Y),
                          same thresholds; without a chart its sigma_estimate
  --threads N             worker threads (default: all cores); the output does not depend on it

Exit codes: 0 all written, 2 bad arguments or an unreadable/unwritable image.
)";

// A RAW/DNG file as 16-bit linear camera RGB (the colour stage's reader, so both stages see the same data).
Result<ImageData> developRaw(const std::string& path) {
    auto cam = pipeline::colour::readCameraImage(path);
    if (!cam) return cam.error();
    const auto& lin = cam->image;
    ImageData img(lin.width, lin.height, 3, PixelType::U16);
    for (int y = 0; y < lin.height; ++y)
        for (int x = 0; x < lin.width; ++x)
            for (int c = 0; c < 3; ++c) img.set(x, y, c, lin.pixel(x, y)[c]);
    return img;
}

int run(std::span<const std::string> args) {
    const std::vector<OptionSpec> spec{{"--out"}, {"--sigma"}, {"--profile"}, {"--threads"}, {"--noise-report"}};
    auto parsed = parseArgs(args, spec);
    if (!parsed) {
        std::fprintf(stderr, "vitrine denoise: %s\n", parsed.message().c_str());
        return kExitUsage;
    }
    auto fail = [](const std::string& m) {
        std::fprintf(stderr, "vitrine denoise: %s\n", m.c_str());
        return kExitUsage;
    };
    if (parsed->positional.empty()) return fail("no input images (see vitrine denoise --help)");
    const auto out = parsed->get("--out");
    if (!out) return fail("--out DIR is required");

    pipeline::denoise::DenoiseSettings settings;
    std::string sigmaSource = "estimated";
    if (auto s = parsed->get("--sigma"); s && *s != "auto") {
        auto v = parseNumber(*s, "--sigma");
        if (!v) return fail(v.message());
        if (*v < 0 || *v > 255) return fail("--sigma: " + *s + " is not in 0..255 (8-bit units)");
        settings.sigma = *v;
        sigmaSource = "given";
    }
    if (auto p = parsed->get("--profile")) {
        auto v = pipeline::denoise::parseDenoiseProfile(*p);
        if (!v) return fail("--profile: " + v.message());
        settings.profile = *v;
    }
    if (auto r = parsed->get("--noise-report")) {
        auto saved = pipeline::denoise::readNoiseReport(*r);
        if (!saved) return fail(saved.message());
        if (saved->sigma > 255) return fail(*r + ": sigma " + std::to_string(saved->sigma) + " is not in 0..255");
        if (settings.sigma < 0) {
            settings.sigma = saved->sigma;
            sigmaSource = "from " + *r;
        }
        if (settings.profile == pipeline::denoise::DenoiseProfile::Auto && saved->chart)
            settings.profile = pipeline::denoise::profileForSnr(saved->snrBwDb);
    }
    if (auto t = parsed->get("--threads")) {
        auto v = parseInt(*t, "--threads");
        if (!v) return fail(v.message());
        if (*v < 1 || *v > 1024) return fail("--threads: " + *t + " is not in 1..1024");
        settings.threads = *v;
    }

    // Refuse two inputs that would write the same output before doing any work.
    std::set<std::string> names;
    for (const auto& in : parsed->positional) {
        const std::string name = std::filesystem::path(in).stem().string() + ".tif";
        if (!names.insert(name).second) return fail("two inputs would both write " + name + " in " + *out);
    }
    // The denoised photos go to a new or empty folder, or one of ours: never among a user's files.
    const std::vector<std::filesystem::path> inputs(parsed->positional.begin(), parsed->positional.end());
    const std::vector<std::string> owned(names.begin(), names.end());
    auto folder = pipeline::package::OutputFolder::open(*out, pipeline::package::OutputMode::Add, inputs, owned, "vitrine denoise");
    if (!folder) return fail(folder.message());

    int status = kExitOk;
    for (const auto& in : parsed->positional) {
        const bool raw = pipeline::colour::isRawFile(in);
        auto image = raw ? developRaw(in) : readImage(in);
        if (!image) {
            std::fprintf(stderr, "vitrine denoise: %s\n", image.message().c_str());
            status = kExitUsage;
            continue;
        }
        const auto t0 = std::chrono::steady_clock::now();
        auto result = pipeline::denoise::denoiseCbm3d(*image, settings);
        if (!result) {
            std::fprintf(stderr, "vitrine denoise: %s: %s\n", in.c_str(), result.message().c_str());
            status = kExitUsage;
            continue;
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto target = std::filesystem::path(*out) / (std::filesystem::path(in).stem().string() + ".tif");
        if (auto w = pipeline::denoise::writeTiff(target, result->image); !w) {
            std::fprintf(stderr, "vitrine denoise: %s\n", w.message().c_str());
            status = kExitUsage;
            continue;
        }
        std::printf("%s -> %s: sigma %.2f (%s), profile %s, %.2f s%s\n", in.c_str(), target.c_str(), result->sigma,
                    sigmaSource.c_str(), pipeline::denoise::denoiseProfileName(result->profile).c_str(), seconds,
                    raw ? " (RAW developed linearly: colour-correct it with --encoding linear)" : "");
    }
    if (auto p = folder->publish(); !p) return fail(p.message());
    return status;
}

const Registrar kRegistrar{{"denoise", "CBM3D denoising of photographs (16-bit TIFF out)", kUsage, run}};

} // namespace
} // namespace vitrine::app
