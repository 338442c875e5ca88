#include "vitrine/pipeline/colour/calibrate.h"

#include "vitrine/pipeline/colour/chart_detect.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <limits>

namespace vitrine::pipeline::colour {

namespace vc = vitrine::colour;

Result<Calibration> calibrateChart(const LinearImage& image, const CalibrateSettings& settings) {
    if (image.empty()) return makeError("colour calibrate: the image is empty");
    auto ref = loadReference(settings.reference, settings.referenceCsv);
    if (!ref) return ref.error();
    ChartCorners corners;
    std::string how;
    if (settings.corners) {
        corners = *settings.corners;
        how = "given corners";
    } else {
        DetectSettings ds;
        ds.referenceCsv = settings.referenceCsv;
        auto found = detectChart(image, ds);
        if (!found) return found.error();
        corners = *found;
        how = "detected";
    }
    auto H = chartHomography(corners, image.width, image.height, 16, settings.sampling.halfSize);
    if (!H) return H.error();
    auto samples = samplePatches(image, *H, settings.sampling);
    if (!samples) return samples.error();
    if (auto ok = checkNeutralRow(*samples); !ok) return ok.error();

    std::array<vc::Vec3, kPatchCount> cam;
    std::array<bool, kPatchCount> use;
    for (int k = 0; k < kPatchCount; ++k) {
        cam[k] = (*samples)[k].rgb;
        use[k] = !(*samples)[k].saturated && !(*samples)[k].glare;
    }
    auto fit = fitColourModel(cam, use, *ref, settings.fit);
    if (!fit) return fit.error();

    Calibration out;
    out.model = fit->model;
    out.encoding = settings.input.encoding;
    auto& r = out.report;
    r.reference = ref->name;
    r.referenceSource = ref->source;
    r.method = fitMethodName(fit->model.method) + (fit->score.tone ? "+tone" : "");
    r.chart = how;
    r.corners = corners;
    r.scores = fit->scores;
    r.de00LooMean = fit->score.looMean;
    r.de00LooMax = fit->score.looMax;
    const auto centres = patchCentres(*H);
    int used = 0, neutrals = 0;
    for (int k = 0; k < kPatchCount; ++k) {
        auto& p = r.patches[k];
        const auto& s = (*samples)[k];
        p.name = ref->patchNames[k];
        p.centre = centres[k];
        p.camera = s.rgb;
        p.referenceLab = ref->labD50[k];
        p.correctedLab = out.model.toLabD50(s.rgb);
        p.de00 = vc::deltaE2000(p.correctedLab, p.referenceLab);
        p.de00Loo = fit->score.looDe[k];
        p.deltaL = p.correctedLab[0] - p.referenceLab[0];
        p.saturated = s.saturated;
        p.glare = s.glare;
        p.used = use[k];
        if (p.used) {
            ++used;
            r.de00Mean += p.de00;
            r.de00Max = std::max(r.de00Max, p.de00);
            r.deltaLMean += std::abs(p.deltaL);
        }
        // Exposure error from B4-E4 (neutral 8 .. neutral 3.5), as in the seed's Table 6.
        if (k >= kWhitePatch + 1 && k <= kBlackPatch - 1 && p.used) {
            const double yc = vc::labToXyz(p.correctedLab, vc::kWhiteD50)[1];
            const double yr = vc::labToXyz(p.referenceLab, vc::kWhiteD50)[1];
            const double yi = vc::linearSrgbToXyz(p.camera)[1];
            if (yc > 0 && yr > 0 && yi > 0)
                r.exposureErrorStops += std::log2(yc / yr), r.inputExposureStops += std::log2(yi / yr), ++neutrals;
        }
    }
    r.de00Mean /= used;
    r.deltaLMean /= used;
    r.exposureErrorStops = neutrals ? r.exposureErrorStops / neutrals : std::numeric_limits<double>::quiet_NaN();
    r.inputExposureStops = neutrals ? r.inputExposureStops / neutrals : std::numeric_limits<double>::quiet_NaN();
    return out;
}

Result<Calibration> calibrateChartFile(const std::filesystem::path& path, const CalibrateSettings& settings) {
    auto img = readCameraImage(path, settings.input);
    if (!img) return img.error();
    CalibrateSettings s = settings;
    s.input.encoding = img->encoding;
    auto cal = calibrateChart(img->image, s);
    if (!cal) return makeError(path.string() + ": " + cal.message());
    return cal;
}

namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json vec(const vc::Vec3& v) { return nlohmann::json::array({num(v[0]), num(v[1]), num(v[2])}); }

} // namespace

std::string reportJson(const CalibrationReport& r) {
    nlohmann::json j;
    j["reference"] = r.reference;
    j["method"] = r.method;
    j["de00_mean"] = num(r.de00Mean);
    j["de00_max"] = num(r.de00Max);
    j["de00_loo_mean"] = num(r.de00LooMean);
    j["de00_loo_max"] = num(r.de00LooMax);
    j["delta_L_mean"] = num(r.deltaLMean);
    j["exposure_error_stops"] = num(r.exposureErrorStops);
    auto& patches = j["patches"] = nlohmann::json::array();
    for (int k = 0; k < kPatchCount; ++k) {
        const auto& p = r.patches[k];
        patches.push_back({{"index", k + 1},
                           {"name", p.name},
                           {"centre_px", {num(p.centre.x), num(p.centre.y)}},
                           {"camera_rgb", vec(p.camera)},
                           {"reference_lab_d50", vec(p.referenceLab)},
                           {"corrected_lab_d50", vec(p.correctedLab)},
                           {"de00", num(p.de00)},
                           {"de00_loo", num(p.de00Loo)},
                           {"delta_L", num(p.deltaL)},
                           {"saturated", p.saturated},
                           {"glare", p.glare},
                           {"used", p.used}});
    }
    return j.dump(2) + "\n";
}

std::string reportTable(const CalibrationReport& r) {
    std::string out;
    char line[256];
    std::snprintf(line, sizeof line, "reference %s (%s); chart: %s; method %s\n", r.reference.c_str(),
                  r.referenceSource.c_str(), r.chart.c_str(), r.method.c_str());
    out += line;
    out += " #  patch                  ref L*   a*      b*     | out L*   a*      b*     | dE00  LOO   flags\n";
    for (int k = 0; k < kPatchCount; ++k) {
        const auto& p = r.patches[k];
        std::snprintf(line, sizeof line, "%2d  %-22.22s %6.2f %7.2f %7.2f | %6.2f %7.2f %7.2f | %5.2f %5.2f %s%s\n", k + 1,
                      p.name.c_str(), p.referenceLab[0], p.referenceLab[1], p.referenceLab[2], p.correctedLab[0],
                      p.correctedLab[1], p.correctedLab[2], p.de00, p.de00Loo, p.saturated ? "saturated " : "",
                      p.glare ? "glare" : "");
        out += line;
    }
    std::snprintf(line, sizeof line,
                  "dE00 mean %.2f max %.2f | leave-one-out mean %.2f max %.2f | mean |dL*| %.2f | exposure error %+.2f stops "
                  "(input before correction %+.2f stops)\n",
                  r.de00Mean, r.de00Max, r.de00LooMean, r.de00LooMax, r.deltaLMean, r.exposureErrorStops,
                  r.inputExposureStops);
    out += line;
    out += "methods (leave-one-out mean / max, training mean):";
    for (const auto& s : r.scores) {
        std::snprintf(line, sizeof line, "%s  %s%s %.2f/%.2f (%.2f)", (&s - r.scores.data()) % 4 ? "" : "\n ",
                      fitMethodName(s.method).c_str(), s.tone ? "+tone" : "", s.looMean, s.looMax, s.trainMean);
        out += line;
    }
    out += "\n";
    return out;
}

} // namespace vitrine::pipeline::colour
