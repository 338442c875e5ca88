// report.html from report.json (report_html.h).
#include "vitrine/pipeline/report/report_html.h"

#include "vitrine/atomic_file.h"
#include "vitrine/colour.h"
#include "vitrine/pipeline/derive/deviation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string_view>

namespace vitrine::pipeline::report {
namespace {

using nlohmann::json;

std::string escape(const std::string& s) {
    std::string o;
    o.reserve(s.size());
    for (char c : s) {
        switch (c) {
        case '&': o += "&amp;"; break;
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '"': o += "&quot;"; break;
        default: o += c;
        }
    }
    return o;
}

std::string number(double v, int digits = 4) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    return b;
}

// Figures rounded to what they mean for a curator (issue 17): lengths to a hundredth of a millimetre
// under 10 mm (a phone scan resolves about that), a tenth under 100, whole millimetres above; percentages
// to whole per cent from 10 %; colour differences and PSNR to one decimal (1 ΔE00 is about the smallest
// difference an observer sees side by side, Sharma et al. 2005). The "all figures" part keeps the exact
// values.
std::string fixed(double v, int decimals) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    return b;
}

std::string mmNumber(double v) {
    if (!std::isfinite(v)) return "—";
    const double a = std::abs(v);
    return fixed(v, a == 0 ? 0 : a < 0.01 ? 3 : a < 10 ? 2 : a < 100 ? 1 : 0);
}

std::string mmText(double v) { return std::isfinite(v) ? mmNumber(v) + " mm" : "—"; }

std::string percentText(double v) {
    if (!std::isfinite(v)) return "—";
    const double a = std::abs(v);
    return fixed(v, a >= 10 ? 0 : a >= 1 ? 1 : 2) + " %";
}

std::string bytesText(std::uintmax_t n) {
    if (n < 1000) return std::to_string(n) + " bytes";
    const double k = double(n) / 1000.0;
    if (k < 1000) return fixed(k, k < 10 ? 1 : 0) + " kB";
    const double m = k / 1000.0;
    return fixed(m, m < 10 ? 1 : 0) + " MB";
}

// A term with its one-line explanation on hover (and in the glossary at the end of the page).
struct Term {
    const char* name;
    const char* explanation;
};
constexpr Term kTerms[] = {
    {"mean", "the average signed distance from the master: positive where the model lies outside it"},
    {"σ", "standard deviation: how much the distances spread around their mean"},
    {"RMS", "root mean square distance: the typical size of a deviation, whatever its sign"},
    {"Hausdorff", "the largest distance between the two surfaces: the worst place"},
    {"within ±1σ", "the share of the surface whose deviation lies within one standard deviation of the mean"},
    {"PSNR", "peak signal-to-noise ratio of one picture against another, in decibels: higher is closer; above 30 dB the two are hard to tell apart"},
    {"ΔE00", "CIEDE2000 colour difference: about 1 is the smallest difference an observer sees side by side, above 5 the colours look different"},
    {"fill rate", "the share of the texture's area that the model's surface covers"},
    {"texel", "the size on the object of one pixel of the texture"},
    {"misses", "texels whose ray from the model's surface found no master surface to take its detail from"},
    {"ambiguous", "texels whose ray met the master at more than one nearly equal distance"},
};

std::string term(const char* name) {
    for (const Term& t : kTerms)
        if (std::string_view(t.name) == name) return std::string("<abbr title=\"") + t.explanation + "\">" + name + "</abbr>";
    return name;
}

// A scalar as text; numbers with 6 significant digits (figures in mm keep micrometres).
std::string scalar(const json& v) {
    if (v.is_null()) return "—";
    if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
    if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
    if (v.is_number()) return number(v.get<double>(), 6);
    if (v.is_string()) return escape(v.get<std::string>());
    return escape(v.dump());
}

// Nested tables for the "all figures" part. Arrays of scalars print inline; long arrays are cut.
void table(std::string& out, const json& j, int depth) {
    if (!j.is_object() && !j.is_array()) {
        out += scalar(j);
        return;
    }
    if (j.is_array()) {
        bool scalars = true;
        for (const auto& e : j) scalars &= !e.is_object() && !e.is_array();
        if (scalars) {
            std::string s;
            size_t n = 0;
            for (const auto& e : j) {
                if (n++ == 16) {
                    s += ", … (" + std::to_string(j.size()) + " values)";
                    break;
                }
                s += (s.empty() ? "" : ", ") + scalar(e);
            }
            out += "[" + s + "]";
            return;
        }
        out += "<ol>";
        for (const auto& e : j) {
            out += "<li>";
            table(out, e, depth + 1);
            out += "</li>";
        }
        out += "</ol>";
        return;
    }
    out += "<table class=\"kv\">";
    for (auto it = j.begin(); it != j.end(); ++it) {
        out += "<tr><th>" + escape(it.key()) + "</th><td>";
        table(out, it.value(), depth + 1);
        out += "</td></tr>";
    }
    out += "</table>";
}

const json* at(const json& j, std::initializer_list<const char*> path) {
    const json* p = &j;
    for (const char* k : path) {
        if (!p->is_object() || !p->contains(k)) return nullptr;
        p = &(*p)[k];
    }
    return p;
}

std::string get(const json& j, std::initializer_list<const char*> path) {
    const json* p = at(j, path);
    return p ? scalar(*p) : "—";
}

std::string mmAndPercent(const json& j, std::initializer_list<const char*> path, double diagonal) {
    const json* p = at(j, path);
    if (!p || !p->is_number()) return "—";
    std::string s = mmText(p->get<double>());
    if (diagonal > 0) s += " (" + percentText(100.0 * p->get<double>() / diagonal) + ")";
    return s;
}

double numberAt(const json& j, std::initializer_list<const char*> path) {
    const json* p = at(j, path);
    return p && p->is_number() ? p->get<double>() : NAN;
}

const ReportFile* findFile(const std::vector<ReportFile>& files, const std::string& path) {
    for (const ReportFile& f : files)
        if (f.path == path) return &f;
    return nullptr;
}

std::string fileLink(const std::vector<ReportFile>& files, const std::string& path) {
    const ReportFile* f = findFile(files, path);
    return "<a href=\"" + escape(path) + "\">" + escape(path) + "</a>" + (f ? " (" + bytesText(f->bytes) + ")" : "");
}

// The files as the page lists them, in path order: the working folders of a run from photos (photos/,
// reconstruction/: hundreds of files) one entry each, the models, maps and pictures one by one.
std::vector<ReportFile> listedFiles(const std::vector<ReportFile>& files) {
    std::map<std::string, std::uintmax_t> listed;
    for (const ReportFile& f : files) {
        std::string path = f.path;
        if (const size_t slash = path.find('/'); slash != std::string::npos) {
            const std::string top = path.substr(0, slash);
            if (top != "derived" && top != "textures" && top != "pictures") path = top + "/";
        }
        listed[path] += f.bytes;
    }
    std::vector<ReportFile> out;
    for (const auto& [path, bytes] : listed) out.push_back({path, bytes});
    return out;
}

// The top of the page: what was made, whether every check passed, what to publish, and the files.
void verdict(std::string& out, const json& r, const std::vector<ReportFile>& files) {
    out += "<section class=\"verdict\"><h2>At a glance</h2>";
    bool passed = true;
    std::vector<std::string> failed;
    if (const json* c = at(r, {"process", "checks_passed"}); c && c->is_boolean()) {
        passed = c->get<bool>();
        if (const json* f = at(r, {"process", "failed_checks"}); f && f->is_array())
            for (const json& x : *f) failed.push_back(x.is_string() ? x.get<std::string>() : x.dump());
    } else if (const json* b = at(r, {"distance", "bound_met"}); b && b->is_boolean() && !b->get<bool>()) {
        passed = false, failed.push_back("the master is further from the scan than its bound");
    }
    if (passed) {
        out += "<p class=\"pass\">✔ Every check passed.</p>";
    } else {
        out += "<p class=\"fail\">✘ " + std::to_string(failed.size()) + (failed.size() == 1 ? " check" : " checks") + " failed:</p><ul>";
        for (const auto& f : failed) out += "<li>" + escape(f) + "</li>";
        out += "</ul>";
    }
    // What was made.
    out += "<ul>";
    if (const json* bb = at(r, {"classification", "bbox_size_mm"}); at(r, {"master"}) && bb && bb->is_array() && bb->size() == 3 &&
        std::all_of(bb->begin(), bb->end(), [](const json& x) { return x.is_number(); }))
        out += "<li>The <b>master model</b>: " + get(r, {"master", "faces"}) + " triangles, " + mmNumber((*bb)[0].get<double>()) + " × " + mmNumber((*bb)[1].get<double>()) + " × " +
               mmText((*bb)[2].get<double>()) +
               ", within " + mmText(numberAt(r, {"distance", "bound_mm"})) + " of the scan, for scholars and restorers.</li>";
    if (const json* lods = at(r, {"derived", "lods"}); lods && lods->is_array())
        for (const json& l : *lods)
            out += "<li>The <b>" + get(l, {"name"}) + "</b> model: " + get(l, {"triangles"}) + " triangles, typically " +
                   mmText(numberAt(l, {"deviation", "rms_mm"})) + " from the master (" + term("RMS") + "), at worst " +
                   mmText(numberAt(l, {"deviation", "hausdorff_mm"})) + ".</li>";
    if (const json* ho = at(r, {"held_out"}); ho && ho->is_object())
        out += "<li>Its colours against photos the texturing did not use: " + fixed(numberAt(r, {"held_out", "mean_psnr_db"}), 1) + " dB " + term("PSNR") +
               ", mean " + term("ΔE00") + " " + fixed(numberAt(r, {"held_out", "mean_delta_e00"}), 1) + ".</li>";
    out += "</ul>";
    // What to publish.
    const bool low = findFile(files, "derived/low.glb") != nullptr, mid = findFile(files, "derived/mid.glb") != nullptr;
    if (low || mid) {
        out += "<p><b>For the museum's website:</b> " + fileLink(files, low ? "derived/low.glb" : "derived/mid.glb");
        if (low && mid) out += "; for more detail, " + fileLink(files, "derived/mid.glb");
        out += ". <b>For scholars:</b> " + fileLink(files, "master.ply") + " (millimetres) or " + fileLink(files, "master.glb") + ".</p>";
    }
    if (const std::vector<ReportFile> listed = listedFiles(files); !listed.empty()) {
        std::uintmax_t total = 0;
        for (const ReportFile& f : listed) total += f.bytes;
        out += "<details><summary>The package's files: " + std::to_string(listed.size()) + ", " + bytesText(total) +
               " in all</summary><div class=\"scroll\"><table class=\"grid\"><tr><th>file</th><th>size</th></tr>";
        for (const ReportFile& f : listed)
            out += "<tr><td><a href=\"" + escape(f.path) + "\">" + escape(f.path) + "</a></td><td>" + bytesText(f.bytes) + "</td></tr>";
        out += "</table></div></details>";
    }
    out += "</section>";
}

// The deviation pictures' colour bar: the colour map of the deviation maps (derive::deviationColour,
// linear RGB), sampled at nine points and encoded to sRGB for CSS, whose gradients interpolate encoded
// values: with the end points alone the bar's half-tones would be darker than the picture's.
std::string colourBar(double rangeMm) {
    std::string stops;
    for (int i = 0; i <= 8; ++i) {
        const glm::vec4 c = derive::deviationColour((double(i) / 4.0 - 1.0) * rangeMm, rangeMm);
        char hex[8];
        std::snprintf(hex, sizeof hex, "#%02x%02x%02x", int(std::lround(255 * colour::srgbEncode(c.r))), int(std::lround(255 * colour::srgbEncode(c.g))),
                      int(std::lround(255 * colour::srgbEncode(c.b))));
        if (i) stops += ',';
        stops += hex;
    }
    return "<div class=\"bar\" style=\"background:linear-gradient(to right," + stops + ")\"></div><div class=\"ticks\"><span>−" + mmText(rangeMm) +
           "</span><span>0</span><span>+" + mmText(rangeMm) + "</span></div>";
}

void glossary(std::string& out) {
    out += "<h2>Terms</h2><dl class=\"terms\">";
    for (const Term& t : kTerms) out += std::string("<dt>") + t.name + "</dt><dd>" + t.explanation + "</dd>";
    out += "</dl>";
}

void summary(std::string& out, const json& r) {
    out += "<h2>Summary</h2><div class=\"scroll\"><table class=\"grid\">";
    const json* diag = at(r, {"classification", "diagonal_mm"});
    const double d = diag && diag->is_number() ? diag->get<double>() : 0.0;
    out += "<tr><th>scan</th><td colspan=\"6\">" + get(r, {"source"}) + " — " + get(r, {"read", "faces"}) +
           " faces, diagonal " + (d > 0 ? mmText(d) : "—") + "</td></tr>";
    if (at(r, {"master"})) {
        out += "<tr><th>master</th><td colspan=\"6\">" + get(r, {"master", "faces"}) + " faces; scan → master max " +
               mmAndPercent(r, {"distance", "input_to_master", "max_mm"}, d) + ", master → scan max " +
               mmAndPercent(r, {"distance", "master_to_input", "max_mm"}, d) + ", bound " + mmText(numberAt(r, {"distance", "bound_mm"})) +
               ", met: " + get(r, {"distance", "bound_met"}) + "</td></tr>";
    }
    if (const json* lods = at(r, {"derived", "lods"}); lods && lods->is_array()) {
        out += "<tr><th>derived</th><th>triangles</th><th>" + term("mean") + "</th><th>" + term("σ") + "</th><th>" + term("RMS") + "</th><th>" +
               term("Hausdorff") + "</th><th>" + term("within ±1σ") + "</th></tr>";
        for (const json& l : *lods) {
            std::string name = get(l, {"name"});
            if (const json* q = at(l, {"quad", "quad_fraction"}); q && q->is_number()) // a quad-dominant level: its polygons
                name += "<br><small>" + get(l, {"quad", "quads"}) + " quads + " + get(l, {"quad", "triangles"}) + " triangles (" +
                        number(100.0 * q->get<double>(), 3) + " % quads), " + get(l, {"obj_file"}) + "</small>";
            out += "<tr><td>" + name + "</td><td>" + get(l, {"triangles"}) + "</td><td>" +
                   mmAndPercent(l, {"deviation", "mean_mm"}, 0) + "</td><td>" + mmAndPercent(l, {"deviation", "stddev_mm"}, 0) +
                   "</td><td>" + mmAndPercent(l, {"deviation", "rms_mm"}, 0) + "</td><td>" +
                   mmAndPercent(l, {"deviation", "hausdorff_mm"}, d) + "</td><td>" + percentText(numberAt(l, {"deviation", "within_one_sigma_percent"})) +
                   "</td></tr>";
        }
    }
    if (const json* bake = at(r, {"bake", "lods"}); bake && bake->is_array()) {
        out += "<tr><th>maps</th><th>texture</th><th>charts</th><th>" + term("fill rate") + "</th><th>" + term("texel") + "</th><th>" + term("misses") +
               "</th><th>" + term("ambiguous") + "</th></tr>";
        for (const json& l : *bake) {
            out += "<tr><td>" + get(l, {"name"}) + "</td><td>" + get(l, {"atlas", "texture_size"}) + " px</td><td>" +
                   get(l, {"atlas", "charts"}) + "</td><td>" + percentText(100.0 * numberAt(l, {"atlas", "fill_rate"})) + "</td><td>" +
                   mmText(numberAt(l, {"atlas", "texel_size_mm"})) + "</td><td>" + get(l, {"bake", "misses"}) + "</td><td>" +
                   get(l, {"bake", "ambiguous"}) + "</td></tr>";
        }
    }
    if (const json* ev = at(r, {"evidence", "comparisons"}); ev && ev->is_array()) {
        out += "<tr><th>evidence</th><th colspan=\"2\">image</th><th>" + term("PSNR") + " vs master</th><th>mean " + term("ΔE00") +
               "</th><th colspan=\"2\">pixels compared</th></tr>";
        for (const json& e : *ev) {
            out += "<tr><td>" + get(e, {"model"}) + "</td><td colspan=\"2\">" + get(e, {"image"}) + "</td><td>" + fixed(numberAt(e, {"psnr_db"}), 1) +
                   " dB</td><td>" + fixed(numberAt(e, {"mean_delta_e00"}), 1) + "</td><td colspan=\"2\">" + get(e, {"pixels"}) + "</td></tr>";
        }
    }
    out += "</table></div>";
}

} // namespace

Result<std::string> reportHtml(const std::string& reportJson, const std::vector<Picture>& pictures, const std::vector<ReportFile>& files) {
    const json r = json::parse(reportJson, nullptr, false);
    if (r.is_discarded() || !r.is_object()) return makeError("report.json is not a JSON object");
    std::string out = R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1"><title>Vitrine report</title>
<style>
body{font-family:system-ui,sans-serif;margin:1em auto;padding:0 1em;max-width:1200px;color:#222;overflow-wrap:break-word}
table{border-collapse:collapse;margin:.5em 0}th,td{border:1px solid #ccc;padding:.2em .5em;text-align:left;vertical-align:top}
table.kv th{background:#f4f4f4;font-weight:normal}table.grid th{background:#eee}
.scroll{overflow-x:auto;max-width:100%}
figure{display:inline-block;margin:.5em;max-width:min(380px,100%);vertical-align:top}figure img{max-width:100%;height:auto;border:1px solid #ccc}
figcaption{font-size:.9em}details{margin:.5em 0}.bar{height:10px;border:1px solid #ccc;margin-top:.2em}
.ticks{display:flex;justify-content:space-between;gap:.5em;font-size:.8em}abbr{text-decoration:underline dotted;cursor:help}
.verdict{border:1px solid #ccc;border-radius:6px;padding:.2em 1em;background:#fafafa}.pass{color:#1a7f37;font-weight:bold}.fail{color:#b3261e;font-weight:bold}
dl.terms dt{font-weight:bold}dl.terms dd{margin:0 0 .4em 1.5em}
@media (max-width:600px){body{font-size:15px}th,td{padding:.15em .3em}figure{display:block;margin:.5em 0}}
@media print{body{max-width:none;margin:0}details{display:block}details>summary{list-style:none}a{color:inherit;text-decoration:none}.scroll{overflow:visible}figure{break-inside:avoid}}
</style></head><body>
)";
    // The artefact's file name as the title; its whole path is in the summary.
    std::string title = get(r, {"source"});
    if (const size_t slash = title.find_last_of('/'); slash != std::string::npos && slash + 1 < title.size()) title = title.substr(slash + 1);
    out += "<h1>Vitrine report: " + title + "</h1>";
    out += "<p>Every length is in millimetres (percentages are of the bounding-box diagonal); colour differences are CIEDE2000. "
           "Underlined terms explain themselves when pointed at, and in the list of terms at the end.</p>";
    verdict(out, r, files);
    summary(out, r);
    // Pictures, grouped by section in the order the sections first appear.
    std::vector<std::string> order;
    std::map<std::string, std::vector<const Picture*>> bySection;
    for (const Picture& p : pictures) {
        if (!bySection.count(p.section)) order.push_back(p.section);
        bySection[p.section].push_back(&p);
    }
    if (!pictures.empty()) out += "<h2>Pictures</h2>";
    for (const std::string& s : order) {
        out += "<h3>" + escape(s) + "</h3>";
        for (const Picture* p : bySection[s])
            out += "<figure><a href=\"" + escape(p->file) + "\"><img src=\"" + escape(p->file) + "\" alt=\"" + escape(p->caption) + "\"></a>" +
                   (p->scaleMm > 0 ? colourBar(p->scaleMm) : std::string()) + "<figcaption>" + escape(p->caption) + "</figcaption></figure>";
    }
    out += "<h2>All figures (report.json)</h2>";
    for (auto it = r.begin(); it != r.end(); ++it) {
        out += "<details" + std::string(it.value().is_object() ? "" : " open") + "><summary>" + escape(it.key()) + "</summary><div class=\"scroll\">";
        table(out, it.value(), 0);
        out += "</div></details>";
    }
    glossary(out);
    out += "</body></html>\n";
    return out;
}

Result<std::filesystem::path> writeReportHtml(const std::filesystem::path& dir, const std::vector<Picture>& pictures, const std::vector<ReportFile>& files) {
    const auto jsonPath = dir / "report.json";
    auto bytes = readFile(jsonPath, size_t(64) << 20);
    if (!bytes) return bytes.error();
    std::error_code ec;
    for (const Picture& p : pictures)
        if (!std::filesystem::is_regular_file(dir / p.file, ec))
            return makeError((dir / p.file).string() + ": picture for the report is missing");
    auto html = reportHtml(std::string(bytes->begin(), bytes->end()), pictures, files);
    if (!html) return makeError(jsonPath.string() + ": " + html.message());
    const auto out = dir / "report.html";
    if (auto w = writeFileAtomically(out, std::string_view(*html)); !w) return w.error();
    return out;
}

} // namespace vitrine::pipeline::report
