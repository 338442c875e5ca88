// report.html from report.json (report_html.h).
#include "vitrine/pipeline/report/report_html.h"

#include "vitrine/atomic_file.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>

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
    std::string s = number(p->get<double>(), 4) + " mm";
    if (diagonal > 0) s += " (" + number(100.0 * p->get<double>() / diagonal, 3) + " %)";
    return s;
}

void summary(std::string& out, const json& r) {
    out += "<h2>Summary</h2><table class=\"grid\">";
    const json* diag = at(r, {"classification", "diagonal_mm"});
    const double d = diag && diag->is_number() ? diag->get<double>() : 0.0;
    out += "<tr><th>scan</th><td colspan=\"6\">" + get(r, {"source"}) + " — " + get(r, {"read", "faces"}) +
           " faces, diagonal " + (d > 0 ? number(d, 5) + " mm" : "—") + "</td></tr>";
    if (at(r, {"master"})) {
        out += "<tr><th>master</th><td colspan=\"6\">" + get(r, {"master", "faces"}) + " faces; scan → master max " +
               mmAndPercent(r, {"distance", "input_to_master", "max_mm"}, d) + ", master → scan max " +
               mmAndPercent(r, {"distance", "master_to_input", "max_mm"}, d) + ", bound " + get(r, {"distance", "bound_mm"}) +
               " mm, met: " + get(r, {"distance", "bound_met"}) + "</td></tr>";
    }
    if (const json* lods = at(r, {"derived", "lods"}); lods && lods->is_array()) {
        out += "<tr><th>derived</th><th>triangles</th><th>mean</th><th>σ</th><th>RMS</th><th>Hausdorff</th><th>within ±1σ</th></tr>";
        for (const json& l : *lods) {
            std::string name = get(l, {"name"});
            if (const json* q = at(l, {"quad", "quad_fraction"}); q && q->is_number()) // a quad-dominant level: its polygons
                name += "<br><small>" + get(l, {"quad", "quads"}) + " quads + " + get(l, {"quad", "triangles"}) + " triangles (" +
                        number(100.0 * q->get<double>(), 3) + " % quads), " + get(l, {"obj_file"}) + "</small>";
            out += "<tr><td>" + name + "</td><td>" + get(l, {"triangles"}) + "</td><td>" +
                   mmAndPercent(l, {"deviation", "mean_mm"}, 0) + "</td><td>" + mmAndPercent(l, {"deviation", "stddev_mm"}, 0) +
                   "</td><td>" + mmAndPercent(l, {"deviation", "rms_mm"}, 0) + "</td><td>" +
                   mmAndPercent(l, {"deviation", "hausdorff_mm"}, d) + "</td><td>" + get(l, {"deviation", "within_one_sigma_percent"}) +
                   " %</td></tr>";
        }
    }
    if (const json* bake = at(r, {"bake", "lods"}); bake && bake->is_array()) {
        out += "<tr><th>maps</th><th>texture</th><th>charts</th><th>fill rate</th><th>texel</th><th>misses</th><th>ambiguous</th></tr>";
        for (const json& l : *bake) {
            out += "<tr><td>" + get(l, {"name"}) + "</td><td>" + get(l, {"atlas", "texture_size"}) + " px</td><td>" +
                   get(l, {"atlas", "charts"}) + "</td><td>" + get(l, {"atlas", "fill_rate"}) + "</td><td>" +
                   get(l, {"atlas", "texel_size_mm"}) + " mm</td><td>" + get(l, {"bake", "misses"}) + "</td><td>" +
                   get(l, {"bake", "ambiguous"}) + "</td></tr>";
        }
    }
    if (const json* ev = at(r, {"evidence", "comparisons"}); ev && ev->is_array()) {
        out += "<tr><th>evidence</th><th colspan=\"2\">image</th><th>PSNR vs master</th><th>mean ΔE00</th><th colspan=\"2\">pixels compared</th></tr>";
        for (const json& e : *ev) {
            out += "<tr><td>" + get(e, {"model"}) + "</td><td colspan=\"2\">" + get(e, {"image"}) + "</td><td>" + get(e, {"psnr_db"}) +
                   " dB</td><td>" + get(e, {"mean_delta_e00"}) + "</td><td colspan=\"2\">" + get(e, {"pixels"}) + "</td></tr>";
        }
    }
    out += "</table>";
}

} // namespace

Result<std::string> reportHtml(const std::string& reportJson, const std::vector<Picture>& pictures) {
    const json r = json::parse(reportJson, nullptr, false);
    if (r.is_discarded() || !r.is_object()) return makeError("report.json is not a JSON object");
    std::string out = R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>Vitrine report</title>
<style>
body{font-family:system-ui,sans-serif;margin:2em;max-width:1200px;color:#222}
table{border-collapse:collapse;margin:.5em 0}th,td{border:1px solid #ccc;padding:.2em .5em;text-align:left;vertical-align:top}
table.kv th{background:#f4f4f4;font-weight:normal}table.grid th{background:#eee}
figure{display:inline-block;margin:.5em;max-width:380px}figure img{max-width:380px;border:1px solid #ccc}
figcaption{font-size:.9em}details{margin:.5em 0}
</style></head><body>
)";
    out += "<h1>Vitrine report: " + get(r, {"source"}) + "</h1>";
    out += "<p>Every length is in millimetres (percentages are of the bounding-box diagonal); colour differences are CIEDE2000.</p>";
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
            out += "<figure><a href=\"" + escape(p->file) + "\"><img src=\"" + escape(p->file) + "\" alt=\"" + escape(p->caption) +
                   "\"></a><figcaption>" + escape(p->caption) + "</figcaption></figure>";
    }
    out += "<h2>All figures (report.json)</h2>";
    for (auto it = r.begin(); it != r.end(); ++it) {
        out += "<details" + std::string(it.value().is_object() ? "" : " open") + "><summary>" + escape(it.key()) + "</summary>";
        table(out, it.value(), 0);
        out += "</details>";
    }
    out += "</body></html>\n";
    return out;
}

Result<std::filesystem::path> writeReportHtml(const std::filesystem::path& dir, const std::vector<Picture>& pictures) {
    const auto jsonPath = dir / "report.json";
    auto bytes = readFile(jsonPath, size_t(64) << 20);
    if (!bytes) return bytes.error();
    std::error_code ec;
    for (const Picture& p : pictures)
        if (!std::filesystem::is_regular_file(dir / p.file, ec))
            return makeError((dir / p.file).string() + ": picture for the report is missing");
    auto html = reportHtml(std::string(bytes->begin(), bytes->end()), pictures);
    if (!html) return makeError(jsonPath.string() + ": " + html.message());
    const auto out = dir / "report.html";
    if (auto w = writeFileAtomically(out, std::string_view(*html)); !w) return w.error();
    return out;
}

} // namespace vitrine::pipeline::report
