// Headless Chromium as the page's reader (browser_check.h).
#include "browser_check.h"

#include "testsupport.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace vitrine::test {
namespace {

// Runs after load: counts the images that failed, and measures the horizontal overflow, into
// <pre id="vitrine-check">.
constexpr const char* kProbe = R"(<script>
window.addEventListener('load', function () {
  var imgs = document.images, broken = 0, first = '';
  for (var i = 0; i < imgs.length; ++i)
    if (!imgs[i].complete || imgs[i].naturalWidth === 0) { if (!broken) first = imgs[i].getAttribute('src'); ++broken; }
  // The body's own overflow (what sticks out of it and is not inside a box that scrolls by itself),
  // and, in a real window, the document's beyond the viewport; in a narrowed root the document is
  // always as wide as the 500 px window, so the body's alone counts.
  var root = document.documentElement, body = document.body, narrowed = !!root.dataset.width;
  var w = narrowed ? parseInt(root.dataset.width) : root.clientWidth;
  var over = Math.max(body.scrollWidth - body.clientWidth, narrowed ? 0 : root.scrollWidth - root.clientWidth);
  var pre = document.createElement('pre');
  pre.id = 'vitrine-check';
  pre.textContent = 'images=' + imgs.length + ';broken=' + broken + ';width=' + w + ';overflow=' + Math.max(0, over) + ';first=' + first + ';';
  document.body.appendChild(pre);
});
</script>)";

int field(const std::string& s, const std::string& key) {
    const size_t at = s.find(key + "=");
    return at == std::string::npos ? -1 : std::atoi(s.c_str() + at + key.size() + 1);
}

} // namespace

PageCheck checkPageInChromium(const std::filesystem::path& html, int width, int height) {
    PageCheck r;
    if (runCommand("command -v chromium > /dev/null") != 0) {
        r.message = "chromium is not installed (Debian package chromium; scripts/setup.sh installs it)";
        return r;
    }
    std::string page = readText(html);
    const size_t end = page.rfind("</body>");
    if (end == std::string::npos) {
        r.message = html.string() + ": no </body>";
        return r;
    }
    page.insert(end, kProbe);
    // Headless Chromium's window is at least 500 px wide. A narrower page is laid out in a root of that
    // width instead (the media queries for phones, max-width 600 px, apply at 500 already), and measured
    // against it.
    constexpr int kMinWindow = 500;
    if (width < kMinWindow) {
        const std::string narrow = "<style>html{width:" + std::to_string(width) + "px}</style>";
        const size_t head = page.find("</head>");
        page.insert(head == std::string::npos ? 0 : head, narrow);
        const size_t html = page.find("<html");
        if (html != std::string::npos) page.insert(html + 5, " data-width=\"" + std::to_string(width) + "\"");
    }
    const auto probe = html.parent_path() / (".browser-check-" + html.filename().string());
    writeText(probe, page);
    // A profile of its own per run, so that runs in parallel do not share one; --no-sandbox since tests
    // may run as root; the virtual time budget lets the images load before the DOM is printed.
    const auto profile = scratchDir("chromium-profile-" + std::to_string(width));
    std::string out;
    const std::string cmd = "timeout 60 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run --user-data-dir='" + profile.string() +
                            "' --window-size=" + std::to_string(width) + "," + std::to_string(height) +
                            " --virtual-time-budget=5000 --dump-dom 'file://" + probe.string() + "' 2>/dev/null";
    const int rc = runCommand(cmd, &out);
    std::filesystem::remove(probe);
    const size_t at = out.find("id=\"vitrine-check\">");
    if (rc != 0 || at == std::string::npos) {
        r.message = "chromium exited " + std::to_string(rc) + " without the page's report (" + out.substr(0, 200) + ")";
        return r;
    }
    const std::string report = out.substr(at, out.find("</pre>", at) - at);
    r.ran = true;
    r.images = field(report, "images"), r.brokenImages = field(report, "broken"), r.viewportWidth = field(report, "width"), r.overflowPx = field(report, "overflow");
    if (const size_t f = report.find("first="); f != std::string::npos) r.broken = report.substr(f + 6, report.find(';', f) - f - 6);
    return r;
}

} // namespace vitrine::test
