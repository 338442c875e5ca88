#pragma once
// A page opened in a real browser: Debian's headless Chromium loads a copy of an HTML file (beside it, so
// that its relative links resolve) with a script added that, once the page has loaded, writes what it
// found into the DOM; `chromium --dump-dom` prints that DOM. No driver or npm package is needed.
#include <filesystem>
#include <string>

namespace vitrine::test {

struct PageCheck {
    bool ran = false;          // the browser ran and the script reported
    std::string message;       // why not, when !ran
    int images = 0;            // <img> elements
    int brokenImages = 0;      // of them, those that did not load (naturalWidth 0)
    std::string broken;        // the first broken image's src
    int viewportWidth = 0;     // CSS px
    int overflowPx = 0;        // how far the page is wider than the viewport (0: no horizontal scroll)
};

// Opens `html` at a window of width x height CSS px (under 500 px, the least headless Chromium opens, the
// page is laid out in a root element of that width inside a 500 px window). Fails (ran = false) when Chromium is missing,
// naming the package.
PageCheck checkPageInChromium(const std::filesystem::path& html, int width, int height);

} // namespace vitrine::test
