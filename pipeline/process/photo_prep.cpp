// The photographs before the reconstruction (process/photos.h, preparePhotos): the ColorChecker shot,
// the calibration, the noise, CBM3D where it calls for it, and every photo corrected into stage/photos/.
//
// Order (docs/denoise.md): the stored values -> denoise -> colour correction. CBM3D works on the values as
// stored, where its noise model holds (its sigma is in 8-bit units of the stored values); the correction
// then maps the camera's colours to sRGB.
#include "process_internal.h"

#include "vitrine/colour.h"
#include "vitrine/pipeline/colour/chart_detect.h"
#include "vitrine/pipeline/colour/chart_overlay.h"
#include "vitrine/pipeline/colour/colour_apply.h"
#include "vitrine/pipeline/denoise/cbm3d.h"
#include "vitrine/pipeline/denoise/noise.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

namespace vitrine::pipeline::process {

using detail::format;
using detail::jsonString;
using detail::warn;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool samePath(const fs::path& a, const fs::path& b) {
    std::error_code e1, e2;
    const auto ca = fs::weakly_canonical(a, e1), cb = fs::weakly_canonical(b, e2);
    return !e1 && !e2 && ca == cb;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Stored values -> linear RGB, the way the colour stage decodes files (colour/camera_image.h): integer
// samples through the sRGB curve unless the calibration said linear; float samples as they are.
colour::LinearImage toLinear(const ImageData& img, colour::InputEncoding encoding) {
    colour::LinearImage out(img.width, img.height);
    const bool srgb = img.type != PixelType::F32 && encoding != colour::InputEncoding::Linear;
    const bool grey = img.channels < 3;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const float v = img.get(x, y, grey ? 0 : c);
                out.pixel(x, y)[c] = srgb ? float(vitrine::colour::srgbDecode(v)) : v;
            }
    return out;
}

// Linear sRGB -> an 8-bit sRGB TIFF (IEC 61966-2-1 encoding, clipped to [0, 1]) with the source photo's
// camera metadata (Make, Model, Exif:*): the reconstruction checks that the set comes from one camera, and
// COLMAP takes its focal-length prior from the EXIF. 8-bit because the texturing stores photos as such
// (texture/projective.h, PhotoView) and COLMAP reads 8-bit TIFF; TIFF because it is lossless.
Result<void> writeSrgbTiff(const fs::path& path, const colour::LinearImage& img, const fs::path& source) {
    const int w = img.width, h = img.height;
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
    if (auto in = OIIO::ImageInput::open(source.string())) {
        for (const auto& a : in->spec().extra_attribs) {
            const std::string name = a.name().string();
            if (name == "Make" || name == "Model" || name.rfind("Exif:", 0) == 0) spec.extra_attribs.push_back(a);
        }
        in->close();
    }
    spec.attribute("oiio:ColorSpace", "sRGB");
    spec.attribute("compression", "zip");
    std::vector<std::uint8_t> px(size_t(w) * h * 3);
    for (size_t i = 0; i < px.size(); ++i) {
        const double v = vitrine::colour::srgbEncode(std::clamp(double(img.rgb[i]), 0.0, 1.0));
        px[i] = std::uint8_t(std::lround(255.0 * v));
    }
    auto out = OIIO::ImageOutput::create(path.string());
    if (!out) return makeError(path.string() + ": cannot write a TIFF: " + OIIO::geterror());
    if (!out->open(path.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, px.data()) || !out->close())
        return makeError(path.string() + ": cannot write the corrected photo: " + out->geterror());
    return {};
}

struct ChartShot {
    size_t photo = 0;                   // index into the photos (or npos for --chart outside them)
    fs::path path;
    colour::Calibration calibration;
    colour::LinearImage image;
    double seconds = 0;
};

std::string calibrationSection(const ChartShot* shot, const std::string& how, size_t searched, size_t found, double searchSeconds,
                               const std::string& note) {
    if (!shot)
        return format(R"({"calibrated": false, "chart_photo": null, "photos_searched": %zu, "charts_found": 0, "search_seconds": %.3f, "note": %s})",
                      searched, searchSeconds, jsonString(note).c_str());
    return format(R"({"calibrated": true, "chart_photo": %s, "chart_from": %s, "photos_searched": %zu, "charts_found": %zu, "search_seconds": %.3f, "calibration": %s, "note": %s})",
                  jsonString(shot->path.string()).c_str(), jsonString(how).c_str(), searched, found, searchSeconds,
                  colour::reportJson(shot->calibration.report).c_str(), jsonString(note).c_str());
}

} // namespace

Result<PreparedPhotos> preparePhotos(const std::vector<fs::path>& photos, const fs::path& stage, const PhotoSettings& settings,
                                     const Callbacks& callbacks) {
    PreparedPhotos out;
    {
        std::set<std::string> stems;
        for (const auto& p : photos)
            if (!stems.insert(p.stem().string()).second)
                return makeError(p.string() + ": another photo has the same name; the reconstruction needs one name per photo");
    }

    // 1. The chart shot: the one given, else the photo whose detection fits best (DetectSettings' linear-fit
    //    ΔE00, the detector's own score).
    const auto tSearch = Clock::now();
    std::optional<ChartShot> shot;
    std::vector<size_t> chartPhotos; // photos in which a chart was found
    std::string how;
    colour::CalibrateSettings cs = settings.calibrate;
    if (settings.chart) {
        auto img = colour::readCameraImage(*settings.chart, cs.input);
        if (!img) return img.error();
        cs.input.encoding = img->encoding;
        auto cal = colour::calibrateChart(img->image, cs);
        if (!cal) return makeError(settings.chart->string() + ": the --chart image: " + cal.message());
        shot = ChartShot{size_t(-1), *settings.chart, std::move(*cal), std::move(img->image)};
        how = "--chart";
        for (size_t i = 0; i < photos.size(); ++i)
            if (samePath(photos[i], *settings.chart)) chartPhotos.push_back(shot->photo = i);
    } else {
        double best = 1e300;
        std::optional<colour::Detection> bestDetection;
        std::optional<colour::CameraImage> bestImage;
        for (size_t i = 0; i < photos.size(); ++i) {
            auto img = colour::readCameraImage(photos[i], cs.input);
            if (!img) return img.error();
            auto d = colour::detectChartDetailed(img->image);
            if (callbacks.progress) callbacks.progress("chart search", double(i + 1) / double(photos.size()));
            if (!d) continue;
            chartPhotos.push_back(i);
            if (d->fitDe00 < best) {
                best = d->fitDe00;
                bestDetection = *d;
                bestImage = std::move(*img);
                shot = ChartShot{i, photos[i], {}, {}};
            }
        }
        if (shot) {
            cs.corners = bestDetection->corners;
            cs.input.encoding = bestImage->encoding;
            auto cal = colour::calibrateChart(bestImage->image, cs);
            if (!cal) {
                // Detection found a chart that the calibration cannot use (flagged patches): no calibration, said so.
                warn(callbacks, photos[shot->photo].string() + ": a chart was found but cannot be used: " + cal.message());
                shot.reset();
            } else {
                shot->calibration = std::move(*cal);
                shot->image = std::move(bestImage->image);
                how = "detected";
            }
        }
    }
    const double searchSeconds = secondsSince(tSearch);

    // 2. Which photos are views of the artefact. A chart shot is the calibration's; but a chart found in most
    //    photos stands in the scene (beside the artefact on the turntable), and those photos are views.
    std::vector<bool> isView(photos.size(), true);
    std::string viewsNote;
    if (!chartPhotos.empty() && 2 * chartPhotos.size() <= photos.size()) {
        for (size_t i : chartPhotos) isView[i] = false;
        viewsNote = format("%zu photo(s) showing the chart are the calibration's and take no part in the reconstruction", chartPhotos.size());
    } else if (!chartPhotos.empty()) {
        viewsNote = format("the chart is in %zu of %zu photos: it stands in the scene, and every photo is a view", chartPhotos.size(), photos.size());
    }

    std::string note;
    if (shot) {
        const auto& r = shot->calibration.report;
        out.calibrated = true;
        out.lines.push_back(format("colour: chart %s (%s), %s fit, dE00 mean %.2f max %.2f, leave-one-out mean %.2f", shot->path.string().c_str(),
                                   how.c_str(), r.method.c_str(), r.de00Mean, r.de00Max, r.de00LooMean));
        fs::create_directories(stage / "pictures");
        if (auto w = colour::writeChartOverlay(stage / "pictures" / "chart.png", shot->image, r, cs.sampling.halfSize); !w) return w.error();
        out.pictures.push_back({"pictures/chart.png", "the ColorChecker shot " + shot->path.filename().string() + ", patches as sampled", "Colour"});
        note = viewsNote;
    } else {
        note = format("no ColorChecker found in the %zu photos and no --chart given: the photos are not colour-calibrated", photos.size());
        warn(callbacks, note);
        out.lines.push_back("colour: " + note);
    }
    out.sections.push_back({"colour", calibrationSection(shot ? &*shot : nullptr, how, settings.chart ? 0 : photos.size(), chartPhotos.size(),
                                                         searchSeconds, shot ? note : note + (viewsNote.empty() ? "" : "; " + viewsNote))});

    // 3. Noise: the chart-free estimate on every view (Immerkaer 1996, made robust by the median), and the
    //    chart's own figures (the seed's Eq. 3 and 6) on the chart shot.
    const auto tNoise = Clock::now();
    std::vector<ImageData> images;
    std::vector<double> sigmas;
    for (size_t i = 0; i < photos.size(); ++i) {
        if (!isView[i]) continue;
        auto img = readImage(photos[i]);
        if (!img) return img.error();
        auto s = denoise::estimateNoiseSigma(*img);
        if (!s) return makeError(photos[i].string() + ": noise estimate: " + s.message());
        sigmas.push_back(*s);
        images.push_back(std::move(*img));
        out.sources.push_back(photos[i]);
    }
    if (images.empty()) return makeError("every photo shows the chart: there is no view of the artefact to reconstruct");
    const double sigma = median(sigmas);
    const bool denoiseNow = settings.denoise == DenoiseMode::On || (settings.denoise == DenoiseMode::Auto && sigma > settings.denoiseAboveSigma);
    out.sigmaMedian = sigma;
    out.denoised = denoiseNow;
    for (size_t i : chartPhotos) out.chartPhotos.push_back(photos[i]);
    std::string chartNoise = "null";
    if (shot) {
        auto stored = readImage(shot->path);
        if (!stored) return stored.error();
        auto n = denoise::measureNoise(*stored, &shot->calibration.report.corners);
        if (n) chartNoise = denoise::noiseReportJson(*n);
        else warn(callbacks, shot->path.string() + ": the chart's noise cannot be measured: " + n.message());
    }
    const double noiseSeconds = secondsSince(tNoise);

    // 4. Denoise where called for, correct, write stage/photos/NAME.tif.
    const auto tCorrect = Clock::now();
    fs::create_directories(stage / "photos");
    const colour::InputEncoding encoding = shot ? shot->calibration.encoding : colour::InputEncoding::Auto;
    denoise::DenoiseSettings ds;
    ds.threads = settings.denoiseThreads;
    std::string profile;
    double denoiseSeconds = 0;
    for (size_t i = 0; i < images.size(); ++i) {
        ImageData stored = std::move(images[i]);
        if (denoiseNow) {
            const auto t0 = Clock::now();
            ds.sigma = sigmas[i];
            auto d = denoise::denoiseCbm3d(stored, ds);
            if (!d) return makeError(out.sources[i].string() + ": denoise: " + d.message());
            stored = std::move(d->image);
            profile = denoise::denoiseProfileName(d->profile);
            denoiseSeconds += secondsSince(t0);
        }
        colour::LinearImage lin = toLinear(stored, encoding);
        if (shot) lin = colour::applyModel(lin, shot->calibration.model);
        const fs::path target = stage / "photos" / (out.sources[i].stem().string() + ".tif");
        if (auto w = writeSrgbTiff(target, lin, out.sources[i]); !w) return w.error();
        out.corrected.push_back(target);
        if (callbacks.progress) callbacks.progress(denoiseNow ? "denoise and correct" : "correct", double(i + 1) / double(images.size()));
    }
    const double correctSeconds = secondsSince(tCorrect);

    std::string perPhoto;
    for (size_t i = 0; i < sigmas.size(); ++i)
        perPhoto += (i ? ", " : "") + format(R"({"photo": %s, "sigma_estimate": %.4f})", jsonString(out.sources[i].filename().string()).c_str(), sigmas[i]);
    const char* mode = settings.denoise == DenoiseMode::Auto ? "auto" : settings.denoise == DenoiseMode::On ? "on" : "off";
    out.sections.push_back(
        {"noise", format(R"J({"sigma_median": %.4f, "snr_db": %.3f, "threshold_sigma": %.4g, "threshold_why": "one pixel's noise at 1 CIEDE2000 at mid grey (0.39 L* per 8-bit code at code 128)", "mode": "%s", "denoised": %s, "profile": %s, "units": "8-bit codes of the stored values (Immerkaer 1996, median-robust)", "photos": [%s], "chart": %s, "seconds": {"measure": %.3f, "denoise": %.3f, "correct_and_write": %.3f}})J",
                         sigma, denoise::snrDbForSigma(sigma), settings.denoiseAboveSigma, mode, denoiseNow ? "true" : "false",
                         denoiseNow ? jsonString(profile).c_str() : "null", perPhoto.c_str(), chartNoise.c_str(), noiseSeconds, denoiseSeconds,
                         correctSeconds - denoiseSeconds)});
    out.lines.push_back(format("noise: median sigma %.2f (8-bit codes) over %zu photos, threshold %.2f: %s; %zu photos %s into photos/ in %.1f s", sigma,
                               sigmas.size(), settings.denoiseAboveSigma, denoiseNow ? ("CBM3D, profile " + profile).c_str() : "not denoised",
                               out.corrected.size(), shot ? "corrected" : "copied uncorrected", correctSeconds));
    return out;
}

} // namespace vitrine::pipeline::process
