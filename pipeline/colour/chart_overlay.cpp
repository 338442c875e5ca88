#include "vitrine/pipeline/colour/chart_overlay.h"

#include "vitrine/atomic_file.h"
#include "vitrine/image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace vitrine::pipeline::colour {

namespace {

// 3x5 digit glyphs, one row per 3 bits, top row first.
constexpr unsigned kDigits[10][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
                                     {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
                                     {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};

struct Canvas {
    ImageData img;
    void put(int x, int y, const float (&c)[3]) {
        if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
        for (int k = 0; k < 3; ++k) img.set(x, y, k, c[k]);
    }
    void line(Point2 a, Point2 b, int thick, const float (&c)[3]) {
        const int n = int(std::ceil(std::max(std::abs(b.x - a.x), std::abs(b.y - a.y)))) + 1;
        for (int i = 0; i <= n; ++i) {
            const double t = double(i) / n;
            const int x = int(a.x + t * (b.x - a.x)), y = int(a.y + t * (b.y - a.y));
            for (int dy = -thick / 2; dy <= thick / 2; ++dy)
                for (int dx = -thick / 2; dx <= thick / 2; ++dx) put(x + dx, y + dy, c);
        }
    }
    void text(Point2 centre, const std::string& s, int scale) {
        const int w = int(s.size()) * 4 * scale - scale, h = 5 * scale;
        const int x0 = int(centre.x) - w / 2, y0 = int(centre.y) - h / 2;
        const float black[3] = {0, 0, 0}, white[3] = {1, 1, 1};
        for (int y = y0 - scale; y < y0 + h + scale; ++y)
            for (int x = x0 - scale; x < x0 + w + scale; ++x) put(x, y, black);
        for (size_t i = 0; i < s.size(); ++i) {
            const int d = s[i] - '0';
            for (int r = 0; r < 5; ++r)
                for (int col = 0; col < 3; ++col)
                    if (kDigits[d][r] & (4u >> col))
                        for (int yy = 0; yy < scale; ++yy)
                            for (int xx = 0; xx < scale; ++xx)
                                put(x0 + int(i) * 4 * scale + col * scale + xx, y0 + r * scale + yy, white);
        }
    }
};

} // namespace

Result<void> writeChartOverlay(const std::filesystem::path& path, const LinearImage& image,
                               const CalibrationReport& report, double h) {
    if (image.empty()) return makeError(path.string() + ": no image to draw the overlay on");
    auto H = chartHomography(report.corners, image.width, image.height, 0, h);
    if (!H) return makeError(path.string() + ": " + H.message());
    // Expose so that the white patch reads about 0.9 linear.
    const auto& w = report.patches[kWhitePatch].camera;
    const double peak = std::max({w[0], w[1], w[2]});
    const double gain = peak > 0 ? 0.9 / peak : 1.0;
    Canvas cv{ImageData(image.width, image.height, 3, PixelType::U8)};
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < 3; ++c)
                cv.img.set(x, y, c, float(vitrine::colour::srgbEncode(std::clamp(image.pixel(x, y)[c] * gain, 0.0, 1.0))));
    const Point2 c0 = H->apply({0, 0}), c1 = H->apply({1, 0});
    const double pitch = std::hypot(c1.x - c0.x, c1.y - c0.y);
    const int thick = std::max(1, int(pitch / 40)), scale = std::max(1, int(pitch / 18));
    for (int k = 0; k < kPatchCount; ++k) {
        const double u = k % kChartColumns, v = k / kChartColumns;
        const auto& p = report.patches[k];
        const float green[3] = {0.1f, 1.0f, 0.2f}, red[3] = {1.0f, 0.1f, 0.1f};
        const auto& col = p.used ? green : red;
        const Point2 q[4] = {H->apply({u - h, v - h}), H->apply({u + h, v - h}), H->apply({u + h, v + h}),
                             H->apply({u - h, v + h})};
        for (int i = 0; i < 4; ++i) cv.line(q[i], q[(i + 1) % 4], thick, col);
        cv.text(H->apply({u, v - 0.32}), std::to_string(k + 1), scale);
    }
    // Written here rather than with vitrine::writeImage, which (importer/image.cpp as of this commit)
    // asks OIIO for a writer by ".png" with the dot and gets none.
    return writeAtomically(path, [&](const std::filesystem::path& tmp) -> Result<void> {
        auto out = OIIO::ImageOutput::create(path.filename().string());
        if (!out) return makeError(path.string() + ": no image writer for this extension");
        const OIIO::ImageSpec spec(cv.img.width, cv.img.height, 3, OIIO::TypeDesc::UINT8);
        if (!out->open(tmp.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, cv.img.bytes.data()) || !out->close())
            return makeError(path.string() + ": cannot write the overlay: " + out->geterror());
        return {};
    });
}

} // namespace vitrine::pipeline::colour
