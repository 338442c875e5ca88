#include "dng.h"

#include <tiffio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace vitrine::test {

bool writeLinearDng(const std::filesystem::path& path, int width, int height, const std::vector<float>& rgb) {
    if (rgb.size() != size_t(width) * height * 3) return false;
    TIFF* t = TIFFOpen(path.c_str(), "w");
    if (!t) return false;
    TIFFSetField(t, TIFFTAG_SUBFILETYPE, 0);
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, width);
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, height);
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 16);
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 3);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, 34892);
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(t, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, height);
    TIFFSetField(t, TIFFTAG_MAKE, "Vitrine");
    TIFFSetField(t, TIFFTAG_MODEL, "Synthetic");
    static const unsigned char version[4] = {1, 4, 0, 0}, backward[4] = {1, 1, 0, 0};
    TIFFSetField(t, TIFFTAG_DNGVERSION, version);
    TIFFSetField(t, TIFFTAG_DNGBACKWARDVERSION, backward);
    TIFFSetField(t, TIFFTAG_UNIQUECAMERAMODEL, "Vitrine Synthetic");
    std::uint32_t white[3] = {65535, 65535, 65535};
    TIFFSetField(t, TIFFTAG_WHITELEVEL, 3, white);
    float matrix[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    TIFFSetField(t, TIFFTAG_COLORMATRIX1, 9, matrix);
    float neutral[3] = {1, 1, 1};
    TIFFSetField(t, TIFFTAG_ASSHOTNEUTRAL, 3, neutral);
    TIFFSetField(t, TIFFTAG_CALIBRATIONILLUMINANT1, 21);
    std::vector<std::uint16_t> row(size_t(width) * 3);
    bool ok = true;
    for (int y = 0; y < height && ok; ++y) {
        for (int x = 0; x < width * 3; ++x)
            row[size_t(x)] = std::uint16_t(std::lround(std::clamp(rgb[size_t(y) * width * 3 + x], 0.0f, 1.0f) * 65535));
        ok = TIFFWriteScanline(t, row.data(), std::uint32_t(y), 0) == 1;
    }
    TIFFClose(t);
    return ok;
}

} // namespace vitrine::test
