#pragma once
// The printable marker sheet of assets/markers/ (docs/reconstruct.md, "Markers"): an A3 landscape page
// with twelve ArUco markers of the default dictionary and size (markers.h: 4X4_50, 40 mm) around a free
// central area for the object, a 100 mm scale bar and the printing notes. The file in assets/ is this
// function's output exactly (tests/reconstruct/marker_sheet_test.cpp; scripts/update-goldens.sh MarkerSheet
// rewrites it).
#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace vitrine::pipeline::reconstruct {

struct SheetMarker {
    int id = -1;
    glm::dvec2 centre{0.0}; // mm from the page's top-left corner, x right, y down
};

struct MarkerSheet {
    double widthMm = 420, heightMm = 297; // A3 landscape
    double markerMm = 40;                 // the black square's side
    std::string dictionary;
    std::vector<SheetMarker> markers;     // ids 0..11 clockwise from the top-left
};

// The default sheet's layout.
MarkerSheet defaultMarkerSheet();
// The sheet as SVG (mm units, black squares as paths from the dictionary's bits).
std::string markerSheetSvg(const MarkerSheet& sheet);

} // namespace vitrine::pipeline::reconstruct
