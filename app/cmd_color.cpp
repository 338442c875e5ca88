// `vitrine color calibrate|apply`: target-based colour correction (issue 8). Parses arguments into
// the colour stage's Settings and maps results to exit codes; the work is in pipeline/colour/.
#include "args.h"
#include "command.h"

#include "vitrine/pipeline/package/output_folder.h"
#include "vitrine/atomic_file.h"
#include "vitrine/pipeline/colour/calibrate.h"
#include "vitrine/pipeline/colour/chart_overlay.h"
#include "vitrine/pipeline/colour/colour_apply.h"
#include "vitrine/pipeline/colour/colour_profile.h"

#include <cstdio>

namespace vitrine::app {
namespace {

namespace pc = vitrine::pipeline::colour;

constexpr const char* kUsage =
    "usage: vitrine color calibrate IMAGE --out PROFILE.json [options]\n"
    "       vitrine color apply --profile PROFILE.json IMAGES... --out DIR [--linear] [--encoding E]\n\n"
    "calibrate: finds a ColorChecker Classic/Passport (or takes its corners), fits camera RGB -> XYZ and\n"
    "reports CIEDE2000 against the reference set; prints a table, writes the profile (and report).\n"
    "  --reference xrite2014|xrite2005|babelcolor   reference set (default xrite2014, X-Rite after Nov 2014)\n"
    "  --reference-file CSV       reference data in the form name,L,a,b,source (default: the built-in copy of\n"
    "                             the published X-Rite and BabelColor values, data/colour/colorchecker_refs.csv)\n"
    "  --corners x0,y0,x1,y1,x2,y2,x3,y3   pixel centres of the patches dark skin, bluish green, black,\n"
    "                             white (in that order); without it the chart is detected\n"
    "  --method auto|wb|linear|rootpoly2|rootpoly3|poly2|poly3   (default auto: lowest leave-one-out dE00)\n"
    "  --no-refine                least squares in XYZ only (no CIEDE2000 refinement)\n"
    "  --encoding auto|srgb|linear   how 8/16-bit files are decoded (default auto; RAW/DNG are always linear)\n"
    "  --overlay FILE.png         picture of the patches found, numbered\n"
    "  --report FILE.json         the report (reference, method, de00_mean, ... , patches)\n"
    "  --max-de00 X               exit 1 when the leave-one-out mean dE00 exceeds X\n"
    "apply: corrects every image with the profile into DIR/<name>.tif (16-bit sRGB, ICC profile embedded).\n"
    "  --linear                   linear-light sRGB primaries (gamma-1.0 ICC profile) instead of the sRGB curve\n"
    "  --encoding auto|srgb|linear   override the profile's input encoding\n"
    "exit codes: 0 ok, 1 --max-de00 exceeded, 2 usage or input error (no chart found, bad corners, ...)\n";

int usageError(const std::string& message) {
    std::fprintf(stderr, "vitrine color: %s\n", message.c_str());
    return kExitUsage;
}

int calibrate(std::span<const std::string> args) {
    static const OptionSpec spec[] = {{"--out"},      {"--reference"}, {"--reference-file"}, {"--corners"},
                                      {"--method"},   {"--encoding"},  {"--overlay"},        {"--report"},
                                      {"--max-de00"}, {"--no-refine", false}};
    auto parsed = parseArgs(args, spec);
    if (!parsed) return usageError(parsed.message());
    const auto& a = *parsed;
    if (a.positional.size() != 1) return usageError("calibrate takes exactly one IMAGE (see --help)");
    if (!a.get("--out")) return usageError("calibrate needs --out PROFILE.json");
    const std::filesystem::path photo = a.positional[0];
    if (auto c = vitrine::pipeline::package::checkOutputFile(*a.get("--out"), std::span(&photo, 1), "vitrine color calibrate"); !c)
        return usageError(c.message());
    pc::CalibrateSettings s;
    if (auto r = a.get("--reference")) {
        auto set = pc::parseReferenceSet(*r);
        if (!set) return usageError(set.message());
        s.reference = *set;
    }
    if (auto f = a.get("--reference-file")) s.referenceCsv = *f;
    if (auto c = a.get("--corners")) {
        auto v = parseNumberList(*c, "--corners", 8);
        if (!v) return usageError(v.message());
        pc::ChartCorners corners;
        for (int i = 0; i < 4; ++i) corners[i] = {(*v)[2 * i], (*v)[2 * i + 1]};
        s.corners = corners;
    }
    if (auto m = a.get("--method")) {
        auto method = pc::parseFitMethod(*m);
        if (!method) return usageError(method.message());
        s.fit.method = *method;
    }
    s.fit.refine = !a.has("--no-refine");
    if (auto e = a.get("--encoding")) {
        auto enc = pc::parseInputEncoding(*e);
        if (!enc) return usageError(enc.message());
        s.input.encoding = *enc;
    }
    double maxDe = -1;
    if (auto m = a.get("--max-de00")) {
        auto v = parseNumber(*m, "--max-de00");
        if (!v || *v <= 0) return usageError(v ? "--max-de00 must be positive" : v.message());
        maxDe = *v;
    }
    const std::string image = a.positional[0];
    auto img = pc::readCameraImage(image, s.input);
    if (!img) return usageError(img.message());
    s.input.encoding = img->encoding;
    auto cal = pc::calibrateChart(img->image, s);
    if (!cal) return usageError(image + ": " + cal.message());
    std::printf("%s", pc::reportTable(cal->report).c_str());
    if (auto ok = pc::saveProfile(*a.get("--out"), *cal); !ok) return usageError(ok.message());
    if (auto r = a.get("--report")) {
        if (auto ok = writeFileAtomically(*r, std::string_view(pc::reportJson(cal->report))); !ok)
            return usageError(*r + ": " + ok.message());
    }
    if (auto o = a.get("--overlay")) {
        if (auto ok = pc::writeChartOverlay(*o, img->image, cal->report, s.sampling.halfSize); !ok)
            return usageError(ok.message());
    }
    if (maxDe > 0 && cal->report.de00LooMean > maxDe) {
        std::fprintf(stderr, "vitrine color: leave-one-out mean dE00 %.2f exceeds --max-de00 %.2f\n",
                     cal->report.de00LooMean, maxDe);
        return kExitCheckFailed;
    }
    return kExitOk;
}

int apply(std::span<const std::string> args) {
    static const OptionSpec spec[] = {{"--profile"}, {"--out"}, {"--encoding"}, {"--linear", false}};
    auto parsed = parseArgs(args, spec);
    if (!parsed) return usageError(parsed.message());
    const auto& a = *parsed;
    if (!a.get("--profile")) return usageError("apply needs --profile PROFILE.json");
    if (!a.get("--out")) return usageError("apply needs --out DIR");
    if (a.positional.empty()) return usageError("apply needs at least one IMAGE");
    auto profile = pc::loadProfile(*a.get("--profile"));
    if (!profile) return usageError(profile.message());
    pc::ApplySettings s;
    s.linearOutput = a.has("--linear");
    if (a.positional.size() > 1) s.progress = vitrine::pipeline::stderrProgress();
    if (auto e = a.get("--encoding")) {
        auto enc = pc::parseInputEncoding(*e);
        if (!enc) return usageError(enc.message());
        s.encoding = *enc;
    }
    std::vector<std::filesystem::path> images(a.positional.begin(), a.positional.end());
    // The corrected photos go to a new or empty folder, or one of ours: never among a user's files.
    std::vector<std::string> owned;
    for (const auto& p : images) owned.push_back(p.stem().string() + ".tif");
    auto folder = vitrine::pipeline::package::OutputFolder::open(*a.get("--out"), vitrine::pipeline::package::OutputMode::Add, images, owned,
                                                                 "vitrine color apply");
    if (!folder) return usageError(folder.message());
    auto out = pc::applyProfile(*profile, images, *a.get("--out"), s);
    if (!out) return usageError(out.message());
    if (auto p = folder->publish(); !p) return usageError(p.message());
    for (const auto& p : *out) std::printf("%s\n", p.string().c_str());
    return kExitOk;
}

int run(std::span<const std::string> args) {
    if (args.empty()) return usageError("expected 'calibrate' or 'apply' (see vitrine color --help)");
    if (args[0] == "calibrate") return calibrate(args.subspan(1));
    if (args[0] == "apply") return apply(args.subspan(1));
    return usageError("unknown subcommand '" + args[0] + "' (expected calibrate or apply)");
}

const Registrar kRegistrar{{"color", "ColorChecker calibration and colour correction to sRGB (CIEDE2000 report)",
                            kUsage, run}};

} // namespace
} // namespace vitrine::app
