// Noise on a ColorChecker's grey patches: the seed's Eq. 3 (RMS noise, slow variations removed,
// normalised to white - black) and Eq. 6 (SNR_BW); the JSON report. The chart geometry (the
// homography from the four corner patches) is the colour stage's (pipeline/colour/chart_geometry.h).
#include "vitrine/pipeline/denoise/noise.h"

#include "vitrine/atomic_file.h"

#include <nlohmann/json.hpp>

#include <cmath>

namespace vitrine::pipeline::denoise {

namespace {

constexpr const char* kGreyNames[6] = {"white", "neutral 8", "neutral 6.5", "neutral 5", "neutral 3.5", "black"};
constexpr double kLuma[3] = {0.2126, 0.7152, 0.0722}; // Rec. 709 / sRGB luma weights

// Least-squares plane a + b x + c y through (x, y, v); returns the residual RMS. Removing the plane
// takes out illumination fall-off across the patch, the seed's "slow variations".
double planeResidualRms(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& vs) {
    const size_t n = vs.size();
    double mx = 0, my = 0, mv = 0;
    for (size_t i = 0; i < n; ++i) mx += xs[i], my += ys[i], mv += vs[i];
    mx /= double(n), my /= double(n), mv /= double(n);
    double sxx = 0, sxy = 0, syy = 0, sxv = 0, syv = 0;
    for (size_t i = 0; i < n; ++i) {
        const double dx = xs[i] - mx, dy = ys[i] - my, dv = vs[i] - mv;
        sxx += dx * dx, sxy += dx * dy, syy += dy * dy, sxv += dx * dv, syv += dy * dv;
    }
    const double det = sxx * syy - sxy * sxy;
    double b = 0, c = 0;
    if (std::abs(det) > 1e-12) {
        b = (sxv * syy - syv * sxy) / det;
        c = (syv * sxx - sxv * sxy) / det;
    }
    double se = 0;
    for (size_t i = 0; i < n; ++i) {
        const double r = vs[i] - mv - b * (xs[i] - mx) - c * (ys[i] - my);
        se += r * r;
    }
    // Three parameters were fitted: divide by n - 3 so the estimate of sigma^2 is unbiased.
    return std::sqrt(se / double(n > 3 ? n - 3 : 1));
}

} // namespace

Result<NoiseReport> measureNoise(const ImageData& image, const ChartCorners* corners, const NoiseSettings& settings) {
    NoiseReport report;
    auto sigma = estimateNoiseSigma(image);
    if (!sigma) return sigma.error();
    report.sigmaEstimate = *sigma;
    if (!corners) return report;
    if (image.channels < 3) return makeError("noise: the chart measurement needs an RGB image");
    if (!(settings.halfSize > 0 && settings.halfSize < 0.5)) return makeError("noise: sample half size must be in (0, 0.5) pitches");
    auto h = colour::chartHomography(*corners, image.width, image.height, 16, settings.halfSize);
    if (!h) return makeError("noise: " + h.message());
    const colour::Homography inv = h->inverse();
    report.chart = true;

    // The grey row is chart row 3 (v = 3), columns u = 0 (white) .. 5 (black).
    for (int k = 0; k < 6; ++k) {
        const colour::Point2 centre = h->apply({double(k), 3.0});
        // A bounding box for the square in the image: map its corners.
        double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
        for (double du : {-settings.halfSize, settings.halfSize})
            for (double dv : {-settings.halfSize, settings.halfSize}) {
                const colour::Point2 p = h->apply({k + du, 3.0 + dv});
                x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
            }
        std::vector<double> xs, ys, vs[4];
        for (int y = std::max(0, int(std::floor(y0))); y <= std::min(image.height - 1, int(std::ceil(y1))); ++y)
            for (int x = std::max(0, int(std::floor(x0))); x <= std::min(image.width - 1, int(std::ceil(x1))); ++x) {
                const colour::Point2 q = inv.apply({x + 0.5, y + 0.5}); // pixel centres
                if (std::abs(q.x - k) > settings.halfSize || std::abs(q.y - 3.0) > settings.halfSize) continue;
                double lum = 0;
                for (int c = 0; c < 3; ++c) {
                    const double v = double(image.get(x, y, c)) * 255.0;
                    if (!std::isfinite(v)) return makeError("noise: NaN or infinite sample in the " + std::string(kGreyNames[k]) + " patch");
                    vs[c].push_back(v);
                    lum += kLuma[c] * v;
                }
                vs[3].push_back(lum);
                xs.push_back(x - centre.x);
                ys.push_back(y - centre.y);
            }
        if (xs.size() < 16)
            return makeError("noise: the " + std::string(kGreyNames[k]) + " patch has " + std::to_string(xs.size()) +
                             " samples (at least 16 needed): the chart is too small or the corners are wrong");
        PatchNoise p;
        p.name = kGreyNames[k];
        p.pixels = int(xs.size());
        for (int c = 0; c < 4; ++c) {
            double m = 0;
            for (double v : vs[c]) m += v;
            p.mean[size_t(c)] = m / double(vs[c].size());
            p.rms[size_t(c)] = planeResidualRms(xs, ys, vs[c]);
        }
        report.greyPatches.push_back(p);
    }
    static constexpr const char* kChannel[4] = {"R", "G", "B", "Y"};
    for (int c = 0; c < 4; ++c) {
        const double white = report.greyPatches.front().mean[size_t(c)], black = report.greyPatches.back().mean[size_t(c)];
        const double range = white - black;
        if (!(range > 0))
            return makeError(std::string("noise: the white patch is not brighter than the black one in ") + kChannel[c] +
                             " (corners in the wrong order?)");
        double sumPercent = 0;
        for (auto& p : report.greyPatches) {
            p.noisePercent[size_t(c)] = 100.0 * p.rms[size_t(c)] / range;                     // seed Eq. 3
            p.snrDb[size_t(c)] = 20.0 * std::log10(std::max(p.mean[size_t(c)], 1e-9) / std::max(p.rms[size_t(c)], 1e-9));
            sumPercent += p.noisePercent[size_t(c)];
        }
        report.noisePercent[size_t(c)] = sumPercent / 6.0;
        // Seed Eq. 6 with N_mid the RMS of the two middle greys (neutral 6.5 and 5).
        const double n65 = report.greyPatches[2].rms[size_t(c)], n5 = report.greyPatches[3].rms[size_t(c)];
        const double nMid = std::sqrt(0.5 * (n65 * n65 + n5 * n5));
        report.snrBwDb[size_t(c)] = 20.0 * std::log10(range / std::max(nMid, 1e-9));
        report.nMid[size_t(c)] = nMid;
    }
    report.sigmaChart = std::sqrt((report.nMid[0] * report.nMid[0] + report.nMid[1] * report.nMid[1] + report.nMid[2] * report.nMid[2]) / 3);
    return report;
}

std::string noiseReportJson(const NoiseReport& report) {
    using nlohmann::json;
    auto channels = [](const std::array<double, 4>& v) { return json{{"R", v[0]}, {"G", v[1]}, {"B", v[2]}, {"Y", v[3]}}; };
    json j;
    j["sigma_estimate"] = report.sigmaEstimate;
    j["chart"] = report.chart;
    if (report.chart) {
        j["noise_percent"] = channels(report.noisePercent);
        j["snr_bw_db"] = channels(report.snrBwDb);
        j["n_mid"] = channels(report.nMid);
        j["sigma_chart"] = report.sigmaChart;
        json patches = json::array();
        json snr = json::object();
        for (const auto& p : report.greyPatches) {
            patches.push_back({{"name", p.name}, {"pixels", p.pixels}, {"mean", channels(p.mean)}, {"rms", channels(p.rms)},
                               {"noise_percent", channels(p.noisePercent)}, {"snr_db", channels(p.snrDb)}});
            snr[p.name] = channels(p.snrDb);
        }
        j["snr_db"] = snr;
        j["patches"] = patches;
    } else {
        j["noise_percent"] = nullptr;
        j["snr_db"] = nullptr;
        j["snr_bw_db"] = nullptr;
    }
    return j.dump(2) + "\n";
}

Result<SavedNoise> readNoiseReport(const std::filesystem::path& path) {
    auto bytes = readFile(path, size_t(16) << 20);
    if (!bytes) return bytes.error();
    const auto j = nlohmann::json::parse(bytes->begin(), bytes->end(), nullptr, false);
    if (j.is_discarded() || !j.is_object()) return makeError(path.string() + ": not a JSON noise report");
    auto number = [&](const nlohmann::json& v, const std::string& key) -> Result<double> {
        if (!v.is_number()) return makeError(path.string() + ": '" + key + "' missing or not a number");
        const double d = v.get<double>();
        if (!std::isfinite(d) || d < 0) return makeError(path.string() + ": '" + key + "' is not a finite non-negative number");
        return d;
    };
    SavedNoise out;
    // j.value("chart", false) threw nlohmann::type_error for a non-boolean (exit 3, "internal error").
    if (j.contains("chart") && !j["chart"].is_boolean())
        return makeError(path.string() + ": 'chart' must be true or false, not " + std::string(j["chart"].type_name()));
    out.chart = j.contains("chart") && j["chart"].get<bool>();
    if (out.chart) {
        auto sigma = number(j.value("sigma_chart", nlohmann::json()), "sigma_chart");
        if (!sigma) return sigma.error();
        const auto bw = j.value("snr_bw_db", nlohmann::json());
        auto snr = number(bw.is_object() ? bw.value("Y", nlohmann::json()) : nlohmann::json(), "snr_bw_db.Y");
        if (!snr) return snr.error();
        out.sigma = *sigma;
        out.snrBwDb = *snr;
    } else {
        auto sigma = number(j.value("sigma_estimate", nlohmann::json()), "sigma_estimate");
        if (!sigma) return sigma.error();
        out.sigma = *sigma;
        out.snrBwDb = std::nan("");
    }
    return out;
}

} // namespace vitrine::pipeline::denoise
