#include "vitrine/pipeline/colour/camera_image.h"

#include "vitrine/image.h"

#include <OpenImageIO/imageio.h>
#include <libraw/libraw.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <memory>

namespace vitrine::pipeline::colour {

Result<InputEncoding> parseInputEncoding(const std::string& name) {
    if (name == "auto") return InputEncoding::Auto;
    if (name == "srgb") return InputEncoding::Srgb;
    if (name == "linear") return InputEncoding::Linear;
    return makeError("unknown input encoding '" + name + "' (expected auto, srgb or linear)");
}

std::string inputEncodingName(InputEncoding e) {
    return e == InputEncoding::Auto ? "auto" : e == InputEncoding::Srgb ? "srgb" : "linear";
}

bool isRawFile(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    static const std::array<const char*, 16> kRaw{".dng", ".cr2", ".cr3", ".crw", ".nef", ".nrw", ".arw", ".srf",
                                                  ".sr2", ".raf", ".orf", ".rw2", ".pef", ".srw", ".3fr", ".iiq"};
    return std::any_of(kRaw.begin(), kRaw.end(), [&](const char* e) { return ext == e; });
}

namespace {

Result<CameraImage> readRaw(const std::filesystem::path& path) {
    const std::string name = path.string();
    auto raw = std::make_unique<LibRaw>();
    auto& p = raw->imgdata.params;
    // A linear development with no camera colour profile: the fit (colour_fit.h) is the only colour
    // transform. output_color = 0 keeps the camera's raw primaries; gamma 1 and no auto-bright keep
    // values proportional to exposure; threshold/fbdd 0 disable LibRaw's wavelet and FBDD denoise;
    // highlight 0 clips rather than reconstructs (reconstructed highlights are not measurements).
    p.output_color = 0;
    p.no_auto_bright = 1;
    p.gamm[0] = 1.0;
    p.gamm[1] = 1.0;
    p.output_bps = 16;
    p.use_camera_wb = 0;
    p.use_auto_wb = 0;
    p.use_camera_matrix = 0;
    p.threshold = 0;
    p.fbdd_noiserd = 0;
    p.highlight = 0;
    p.user_flip = 0;
    p.user_qual = 3; // AHD demosaic
    // Unit channel multipliers: no camera or daylight white balance either; the fit's gains do it.
    for (float& m : p.user_mul) m = 1.0f;
    if (int rc = raw->open_file(name.c_str()); rc != LIBRAW_SUCCESS)
        return makeError(name + ": cannot open RAW file: " + libraw_strerror(rc));
    const auto& s = raw->imgdata.sizes;
    // The shared pixel limit (image.h), for the developed 16-bit RGB image.
    if (auto ok = checkImageSize(name, s.width, s.height, 3, 2); !ok) return ok.error();
    if (int rc = raw->unpack(); rc != LIBRAW_SUCCESS) return makeError(name + ": cannot unpack RAW data: " + libraw_strerror(rc));
    if (int rc = raw->dcraw_process(); rc != LIBRAW_SUCCESS)
        return makeError(name + ": cannot develop RAW data: " + libraw_strerror(rc));
    int rc = 0;
    std::unique_ptr<libraw_processed_image_t, void (*)(libraw_processed_image_t*)> mem(raw->dcraw_make_mem_image(&rc),
                                                                                        LibRaw::dcraw_clear_mem);
    if (!mem || rc != LIBRAW_SUCCESS) return makeError(name + ": cannot develop RAW data: " + libraw_strerror(rc));
    if (mem->type != LIBRAW_IMAGE_BITMAP || mem->bits != 16 || (mem->colors != 3 && mem->colors != 1))
        return makeError(name + ": LibRaw produced an unexpected image layout");
    CameraImage out{LinearImage(mem->width, mem->height), "libraw", InputEncoding::Linear};
    const auto* px = reinterpret_cast<const std::uint16_t*>(mem->data);
    for (size_t i = 0, n = size_t(mem->width) * mem->height; i < n; ++i)
        for (int c = 0; c < 3; ++c) out.image.rgb[i * 3 + c] = px[i * mem->colors + (mem->colors == 3 ? c : 0)] / 65535.0f;
    return out;
}

Result<CameraImage> readOiio(const std::filesystem::path& path, InputEncoding encoding) {
    const std::string name = path.string();
    auto in = OIIO::ImageInput::open(name);
    if (!in) return makeError(name + ": cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    // The shared pixel limit (image.h); samples are read as float or 16-bit below.
    if (auto ok = checkImageSize(name, spec.width, spec.height, spec.nchannels, 4); !ok) return ok.error();
    const bool isFloat = spec.format.basetype == OIIO::TypeDesc::FLOAT || spec.format.basetype == OIIO::TypeDesc::HALF ||
                         spec.format.basetype == OIIO::TypeDesc::DOUBLE;
    if (encoding == InputEncoding::Auto) {
        const std::string cs = spec.get_string_attribute("oiio:ColorSpace");
        const bool saysLinear = cs == "Linear" || cs == "linear" || cs == "scene_linear" || cs == "lin_srgb";
        encoding = (isFloat || saysLinear) ? InputEncoding::Linear : InputEncoding::Srgb;
    }
    const int nc = spec.nchannels;
    const size_t n = size_t(spec.width) * spec.height;
    CameraImage out{LinearImage(spec.width, spec.height), "openimageio", encoding};
    const bool grey = nc < 3; // grey (and grey + alpha) is replicated; RGB(A...) keeps three channels
    if (isFloat) {
        std::vector<float> px(n * nc);
        if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, px.data()))
            return makeError(name + ": cannot decode image: " + in->geterror());
        for (size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c) {
                const float v = px[i * nc + (grey ? 0 : c)];
                if (!std::isfinite(v)) return makeError(name + ": image holds NaN or infinite samples");
                out.image.rgb[i * 3 + c] = encoding == InputEncoding::Srgb ? float(vitrine::colour::srgbDecode(v)) : v;
            }
        return out;
    }
    // Integer files (8-bit ones are widened exactly, v * 257, by OIIO) are decoded through a table.
    std::vector<std::uint16_t> px(n * nc);
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT16, px.data()))
        return makeError(name + ": cannot decode image: " + in->geterror());
    std::vector<float> lut(65536);
    for (int v = 0; v < 65536; ++v)
        lut[v] = encoding == InputEncoding::Srgb ? float(vitrine::colour::srgbDecode(v / 65535.0)) : float(v / 65535.0);
    for (size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) out.image.rgb[i * 3 + c] = lut[px[i * nc + (grey ? 0 : c)]];
    return out;
}

} // namespace

Result<CameraImage> readCameraImage(const std::filesystem::path& path, const InputSettings& settings) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return makeError(path.string() + ": no such image file");
    if (isRawFile(path)) return readRaw(path);
    return readOiio(path, settings.encoding);
}

} // namespace vitrine::pipeline::colour
