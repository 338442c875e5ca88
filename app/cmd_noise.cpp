// `vitrine noise IMAGE [--corners ...] [--report FILE.json]`: noise measurement (issue 9).
#include "args.h"
#include "command.h"

#include "vitrine/atomic_file.h"
#include "vitrine/pipeline/denoise/cbm3d.h"
#include "vitrine/pipeline/denoise/noise.h"

#include <cstdio>

namespace vitrine::app {
namespace {

constexpr std::string_view kUsage = R"(usage: vitrine noise IMAGE [--corners X0,Y0,X1,Y1,X2,Y2,X3,Y3] [--report FILE.json]

Measures the noise of IMAGE's stored values, in 8-bit units (0..255 scale whatever the bit depth).

  --corners ...       pixel centres of the ColorChecker's dark skin, bluish green, black and white
                      patches (in that order). With them: RMS noise of the six grey patches after a
                      fitted plane is removed, as a percentage of the white - black contrast
                      (noise_percent = 100 N / (S_white - S_black)), the SNR of each grey patch for
                      R, G, B and Y (snr_db), and the contrast-to-noise ratio
                      SNR_BW = 20 log10((S_white - S_black) / N_mid) (snr_bw_db); docs/denoise.md
  --report FILE.json  write the figures as JSON (atomically)

Always: sigma_estimate, Immerkaer's chart-free estimate (median variant), and the denoise profile
`vitrine denoise --profile auto` would choose from it.

Exit codes: 0 measured, 2 bad arguments or input.
)";

int run(std::span<const std::string> args) {
    const std::vector<OptionSpec> spec{{"--corners"}, {"--report"}};
    auto parsed = parseArgs(args, spec);
    auto fail = [](const std::string& m) {
        std::fprintf(stderr, "vitrine noise: %s\n", m.c_str());
        return kExitUsage;
    };
    if (!parsed) return fail(parsed.message());
    if (parsed->positional.size() != 1) return fail("expected exactly one IMAGE (see vitrine noise --help)");
    std::optional<pipeline::denoise::ChartCorners> corners;
    if (auto c = parsed->get("--corners")) {
        auto v = parseNumberList(*c, "--corners", 8);
        if (!v) return fail(v.message());
        pipeline::denoise::ChartCorners cc;
        for (int i = 0; i < 4; ++i) cc[size_t(i)] = {(*v)[size_t(2 * i)], (*v)[size_t(2 * i + 1)]};
        corners = cc;
    }
    auto image = readImage(parsed->positional[0]);
    if (!image) return fail(image.message());
    auto report = pipeline::denoise::measureNoise(*image, corners ? &*corners : nullptr);
    if (!report) return fail(parsed->positional[0] + ": " + report.message());

    using pipeline::denoise::denoiseProfileName;
    using pipeline::denoise::profileForSnr;
    using pipeline::denoise::snrDbForSigma;
    std::printf("sigma_estimate %.3f (8-bit units), SNR %.1f dB -> denoise profile %s\n", report->sigmaEstimate,
                snrDbForSigma(report->sigmaEstimate), denoiseProfileName(profileForSnr(snrDbForSigma(report->sigmaEstimate))).c_str());
    if (report->chart) {
        std::printf("%-12s %8s %8s %8s %8s   %s\n", "patch", "rms R", "rms G", "rms B", "rms Y", "SNR dB R/G/B/Y");
        for (const auto& p : report->greyPatches)
            std::printf("%-12s %8.3f %8.3f %8.3f %8.3f   %.1f/%.1f/%.1f/%.1f\n", p.name.c_str(), p.rms[0], p.rms[1], p.rms[2], p.rms[3],
                        p.snrDb[0], p.snrDb[1], p.snrDb[2], p.snrDb[3]);
        std::printf("noise_percent R %.3f G %.3f B %.3f Y %.3f\n", report->noisePercent[0], report->noisePercent[1],
                    report->noisePercent[2], report->noisePercent[3]);
        std::printf("snr_bw_db     R %.2f G %.2f B %.2f Y %.2f\n", report->snrBwDb[0], report->snrBwDb[1], report->snrBwDb[2],
                    report->snrBwDb[3]);
    }
    if (auto path = parsed->get("--report")) {
        const std::string json = pipeline::denoise::noiseReportJson(*report);
        if (auto w = writeFileAtomically(std::filesystem::path(*path), std::string_view(json)); !w) return fail(w.message());
    }
    return kExitOk;
}

const Registrar kRegistrar{{"noise", "noise of a photograph: chart grey patches (SNR, SNR_BW) or chart-free", kUsage, run}};

} // namespace
} // namespace vitrine::app
