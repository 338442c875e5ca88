// The marker options' text (markers.h): "aruco:DICT[:SIZE_MM]" and "A:B=MM".
#include "vitrine/pipeline/reconstruct/markers.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace vitrine::pipeline::reconstruct {
namespace {

bool parseFinite(const std::string& s, double* out) {
    if (s.empty()) return false;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
    *out = v;
    return true;
}

bool parseId(const std::string& s, int* out) {
    if (s.empty() || s.size() > 6) return false;
    for (char c : s)
        if (c < '0' || c > '9') return false;
    *out = std::atoi(s.c_str());
    return true;
}

} // namespace

Result<MarkerSpec> parseMarkerSpec(const std::string& text) {
    const std::string usage = "--markers must be aruco:DICT[:SIZE_MM] (e.g. aruco:4X4_50:40)";
    if (text.rfind("aruco:", 0) != 0) return makeError(usage + "; got '" + text + "'");
    const std::string rest = text.substr(6);
    const size_t colon = rest.find(':');
    MarkerSpec spec;
    spec.dictionary = rest.substr(0, colon);
    if (auto d = arucoDictionary(spec.dictionary); !d) return makeError("--markers: " + d.message());
    spec.sizeMm = 0;
    if (colon != std::string::npos) {
        const std::string size = rest.substr(colon + 1);
        if (!parseFinite(size, &spec.sizeMm) || !(spec.sizeMm > 0))
            return makeError("--markers: the marker size must be a positive number of millimetres; got '" + size + "'");
    }
    return spec;
}

Result<KnownDistance> parseKnownDistance(const std::string& text) {
    const std::string usage = "--scale must be A:B=MM, the distance in mm between the centres of the markers with ids A and B (e.g. 0:5=250.0)";
    const size_t colon = text.find(':'), eq = text.find('=');
    if (colon == std::string::npos || eq == std::string::npos || eq < colon) return makeError(usage + "; got '" + text + "'");
    KnownDistance d;
    if (!parseId(text.substr(0, colon), &d.a) || !parseId(text.substr(colon + 1, eq - colon - 1), &d.b))
        return makeError("--scale: marker ids must be whole numbers >= 0; got '" + text + "'");
    if (d.a == d.b) return makeError("--scale: the two markers must differ; got " + std::to_string(d.a) + " twice");
    if (!parseFinite(text.substr(eq + 1), &d.mm) || !(d.mm > 0))
        return makeError("--scale: the distance must be a positive number of millimetres; got '" + text.substr(eq + 1) + "'");
    return d;
}

} // namespace vitrine::pipeline::reconstruct
