// Units sanity (units_check.h).
#include "vitrine/pipeline/master/units_check.h"

#include <cmath>
#include <cstdio>

namespace vitrine::pipeline::master {
namespace {

struct Unit {
    const char* name;
    double mm;
};
// The units --units takes (importer/scene_reader.cpp, unitToMm).
constexpr Unit kUnits[] = {{"mm", 1.0}, {"cm", 10.0}, {"m", 1000.0}, {"in", 25.4}};
// The size the suggested unit aims at: a bust or a globe, 30 cm. Among the units that make the scan
// plausible, the one nearest to it (in ratio) is the likely one: 0.25 "mm" is far likelier 25 cm (m)
// than 2.5 mm (cm).
constexpr double kTypicalArtefactMm = 300.0;

const char* unitName(double unitToMm) {
    for (const Unit& u : kUnits)
        if (std::abs(u.mm - unitToMm) < 1e-9 * u.mm) return u.name;
    return nullptr;
}

bool plausible(double mm) { return mm >= kMinArtefactDiagonalMm && mm <= kMaxArtefactDiagonalMm; }

} // namespace

std::string formatLength(double mm) {
    char text[64];
    if (std::abs(mm) >= 1000.0) std::snprintf(text, sizeof text, "%.3g m", mm / 1000.0);
    else std::snprintf(text, sizeof text, "%.3g mm", mm);
    return text;
}

SizeCheck checkArtefactSize(const SizeCheckInput& in) {
    SizeCheck out;
    if (plausible(in.diagonalMm)) return out;
    const char* current = unitName(in.unitToMm);
    const bool scaled = in.scaleStepFactor != 1.0;
    // "SCAN is 0.25 mm across: did you mean --units m? (details)"
    std::string head = in.scan + " is " + formatLength(in.diagonalMm) + " across";
    std::string details = "bounding-box diagonal";
    if (in.gltf) details += ", in metres as glTF requires";
    else details += std::string(", read in ") + (current ? current : std::to_string(in.unitToMm) + "-mm units");
    if (scaled) details += ", after the scale step's factor " + std::to_string(in.scaleStepFactor);
    if (in.gltf || scaled) {
        head += scaled ? ": check the --scale distances or the target files" : ": the file's own scale is wrong; --scale with a known distance sets it";
    } else {
        // The diagonal in the file's own numbers, and the unit that brings it nearest a typical artefact.
        const double raw = in.diagonalMm / in.unitToMm;
        const Unit* best = nullptr;
        for (const Unit& u : kUnits) {
            if (std::abs(u.mm - in.unitToMm) < 1e-9 * u.mm || !plausible(raw * u.mm)) continue;
            if (!best || std::abs(std::log(raw * u.mm / kTypicalArtefactMm)) < std::abs(std::log(raw * best->mm / kTypicalArtefactMm)))
                best = &u;
        }
        if (best) {
            head += std::string(": did you mean --units ") + best->name + "?";
            details += std::string("; with --units ") + best->name + " it is " + formatLength(raw * best->mm);
        } else {
            head += ": no --units makes it an artefact's size; check the file's coordinates";
        }
    }
    details += "; an artefact is " + formatLength(kMinArtefactDiagonalMm) + " to " + formatLength(kMaxArtefactDiagonalMm) + " across";
    out.refuse = !in.unitsExplicit;
    out.message = out.refuse ? head + " (" + details + "; give --units explicitly to keep this size)"
                             : "warning: " + head + " (" + details + "; kept because --units was given)";
    return out;
}

} // namespace vitrine::pipeline::master
