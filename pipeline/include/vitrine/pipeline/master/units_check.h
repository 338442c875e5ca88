#pragma once
// Units sanity of the master stage. STL, PLY and OBJ carry no unit, so a scan in metres read as the
// default millimetres becomes a 0.25 mm artefact with a 0.0001 mm distance bound, and every figure after
// it is silently wrong. A museum artefact (a coin to a large statue) is between 1 mm and 20 m across; a
// bounding-box diagonal outside that range after reading and scaling is refused, with the unit that would
// make it plausible, unless --units was given explicitly (then it is only a warning: the operator said so).
#include <optional>
#include <string>

namespace vitrine::pipeline::master {

inline constexpr double kMinArtefactDiagonalMm = 1.0;
inline constexpr double kMaxArtefactDiagonalMm = 20000.0;

struct SizeCheckInput {
    std::string scan;          // the scan's path, for the message
    double diagonalMm = 0;     // bounding-box diagonal after reading (x unitToMm) and the scale step
    double unitToMm = 1;       // what --units gave (1 by default)
    double scaleStepFactor = 1; // the scale step's uniform scale (markers, targets); 1 without them
    bool gltf = false;         // glTF is in metres by specification: --units does not apply
    bool unitsExplicit = false; // --units was on the command line
};

struct SizeCheck {
    bool refuse = false;   // implausible and --units not given
    std::string message;   // empty when plausible; else the refusal or the warning text
};

// "SCAN: the scan is 0.25 mm across (bounding-box diagonal, read in mm): did you mean --units m? ..."
SizeCheck checkArtefactSize(const SizeCheckInput& in);

// "0.25 mm", "3.2 m": a length for messages.
std::string formatLength(double mm);

} // namespace vitrine::pipeline::master
