// The printable marker sheet (marker_sheet.h). The codes are OpenCV's predefined dictionaries
// (cv::aruco::drawMarker at one pixel per cell); everything else is drawn here.
#include "vitrine/pipeline/reconstruct/marker_sheet.h"
#include "vitrine/pipeline/reconstruct/markers.h"

#include <opencv2/aruco.hpp>

#include <sstream>

namespace vitrine::pipeline::reconstruct {
namespace {

std::string mm(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", v);
    std::string s = b;
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
}

} // namespace

MarkerSheet defaultMarkerSheet() {
    MarkerSheet s;
    s.dictionary = kDefaultMarkerDictionary;
    s.markerMm = kDefaultMarkerSizeMm;
    // Centres 35 mm from the page's edges (15 mm of printer margin, then the marker's half side).
    const double l = 35, r = s.widthMm - 35, t = 35, b = s.heightMm - 35;
    int id = 0;
    for (int i = 0; i < 4; ++i) s.markers.push_back({id++, {l + (r - l) * i / 3, t}});          // top, left to right
    for (int i = 1; i <= 2; ++i) s.markers.push_back({id++, {r, t + (b - t) * i / 3}});         // right, top to bottom
    for (int i = 3; i >= 0; --i) s.markers.push_back({id++, {l + (r - l) * i / 3, b}});         // bottom, right to left
    for (int i = 2; i >= 1; --i) s.markers.push_back({id++, {l, t + (b - t) * i / 3}});         // left, bottom to top
    return s;
}

std::string markerSheetSvg(const MarkerSheet& s) {
    auto dictId = arucoDictionary(s.dictionary);
    auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::PREDEFINED_DICTIONARY_NAME(dictId ? *dictId : 0));
    const int cells = dict->markerSize + 2;
    const double cell = s.markerMm / cells;
    std::ostringstream o;
    o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << mm(s.widthMm) << "mm\" height=\"" << mm(s.heightMm) << "mm\" viewBox=\"0 0 " << mm(s.widthMm)
      << " " << mm(s.heightMm) << "\">\n"
      << "<!-- Vitrine marker sheet: ArUco dictionary " << s.dictionary << ", markers of " << mm(s.markerMm)
      << " mm (the black square's side). Print at 100 % (no fit to page). vitrine reconstruct --markers aruco:" << s.dictionary << ":" << mm(s.markerMm)
      << " -->\n"
      << "<rect width=\"" << mm(s.widthMm) << "\" height=\"" << mm(s.heightMm) << "\" fill=\"#fff\"/>\n";
    for (const auto& m : s.markers) {
        cv::Mat bits;
        cv::aruco::drawMarker(dict, m.id, cells, bits, 1);
        const double x0 = m.centre.x - s.markerMm / 2, y0 = m.centre.y - s.markerMm / 2;
        o << "<path fill=\"#000\" d=\"";
        for (int row = 0; row < cells; ++row)
            for (int col = 0; col < cells;) {
                if (bits.at<unsigned char>(row, col)) {
                    ++col;
                    continue;
                }
                int end = col;
                while (end < cells && !bits.at<unsigned char>(row, end)) ++end; // a run of black cells
                // Absolute coordinates, so that neighbouring runs share their rounded edges exactly (no seams).
                o << "M" << mm(x0 + col * cell) << " " << mm(y0 + row * cell) << "H" << mm(x0 + end * cell) << "V" << mm(y0 + (row + 1) * cell) << "H"
                  << mm(x0 + col * cell) << "z";
                col = end;
            }
        o << "\"/>\n";
        // The id, outside the white margin (one cell) around the marker, towards the page's centre.
        const double dy = m.centre.y < s.heightMm / 2 ? s.markerMm / 2 + 2 * cell + 2.5 : -(s.markerMm / 2 + 2 * cell);
        o << "<text x=\"" << mm(m.centre.x) << "\" y=\"" << mm(m.centre.y + dy) << "\" font-family=\"sans-serif\" font-size=\"3.5\" text-anchor=\"middle\">"
          << m.id << "</text>\n";
    }
    // The free area for the object, the scale bar and the notes.
    const double fx = 65, fy = 75, fw = s.widthMm - 130, fh = 120;
    o << "<rect x=\"" << mm(fx) << "\" y=\"" << mm(fy) << "\" width=\"" << mm(fw) << "\" height=\"" << mm(fh)
      << "\" fill=\"none\" stroke=\"#bbb\" stroke-width=\"0.3\" stroke-dasharray=\"3 2\"/>\n"
      << "<text x=\"" << mm(s.widthMm / 2) << "\" y=\"" << mm(fy + fh / 2) << "\" font-family=\"sans-serif\" font-size=\"5\" fill=\"#bbb\" text-anchor=\"middle\">"
      << "place the object here; keep the markers uncovered</text>\n";
    const double bx = s.widthMm / 2 - 50, by = fy + fh + 12;
    o << "<path fill=\"none\" stroke=\"#000\" stroke-width=\"0.3\" d=\"M" << mm(bx) << " " << mm(by) << "h100";
    for (int k = 0; k <= 10; ++k) o << "M" << mm(bx + 10 * k) << " " << mm(by) << "v" << mm(k % 5 == 0 ? -4 : -2);
    o << "\"/>\n"
      << "<text x=\"" << mm(s.widthMm / 2) << "\" y=\"" << mm(by + 5) << "\" font-family=\"sans-serif\" font-size=\"3.5\" text-anchor=\"middle\">"
      << "100 mm: measure it after printing</text>\n"
      << "<text x=\"" << mm(s.widthMm / 2) << "\" y=\"" << mm(by + 10) << "\" font-family=\"sans-serif\" font-size=\"3\" text-anchor=\"middle\">"
      << "ArUco " << s.dictionary << ", " << mm(s.markerMm) << " mm markers. Print at 100 % on matte paper, flat. If a black square does not measure "
      << mm(s.markerMm) << " mm, give what it measures: --markers aruco:" << s.dictionary << ":SIZE_MM</text>\n"
      << "</svg>\n";
    return o.str();
}

} // namespace vitrine::pipeline::reconstruct
