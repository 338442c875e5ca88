#include "vitrine/pipeline/colour/colour_apply.h"

#include "vitrine/atomic_file.h"

#include <OpenImageIO/imageio.h>
#include <lcms2.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <set>

namespace vitrine::pipeline::colour {

namespace vc = vitrine::colour;

LinearImage applyModel(const LinearImage& cam, const ColourModel& model) {
    LinearImage out(cam.width, cam.height);
    tbb::parallel_for(0, cam.height, [&](int y) { model.toLinearSrgb(cam.pixel(0, y), out.pixel(0, y), size_t(cam.width)); });
    return out;
}

namespace {

// The ICC profile bytes: lcms2's built-in sRGB profile, or a linear one with the same primaries
// and D65 white (ICC.1:2010 matrix/TRC profile, gamma 1.0 curves).
Result<std::vector<std::uint8_t>> iccProfile(bool linear) {
    cmsHPROFILE h = nullptr;
    if (!linear) {
        h = cmsCreate_sRGBProfile();
    } else {
        const cmsCIExyY d65{0.3127, 0.3290, 1.0};
        const cmsCIExyYTRIPLE primaries{{0.64, 0.33, 1.0}, {0.30, 0.60, 1.0}, {0.15, 0.06, 1.0}};
        cmsToneCurve* g = cmsBuildGamma(nullptr, 1.0);
        cmsToneCurve* curves[3] = {g, g, g};
        h = cmsCreateRGBProfile(&d65, &primaries, curves);
        cmsFreeToneCurve(g);
        if (h) {
            cmsMLU* desc = cmsMLUalloc(nullptr, 1);
            cmsMLUsetASCII(desc, "en", "US", "Linear sRGB (D65, gamma 1.0)");
            cmsWriteTag(h, cmsSigProfileDescriptionTag, desc);
            cmsMLUfree(desc);
        }
    }
    if (!h) return makeError("lcms2 could not build the ICC profile");
    cmsUInt32Number size = 0;
    cmsSaveProfileToMem(h, nullptr, &size);
    std::vector<std::uint8_t> bytes(size);
    const bool ok = size > 0 && cmsSaveProfileToMem(h, bytes.data(), &size);
    cmsCloseProfile(h);
    if (!ok) return makeError("lcms2 could not serialise the ICC profile");
    return bytes;
}

} // namespace

Result<void> writeCorrectedTiff(const std::filesystem::path& path, const LinearImage& img, bool linear) {
    if (img.empty()) return makeError(path.string() + ": refusing to write an empty image");
    auto icc = iccProfile(linear);
    if (!icc) return makeError(path.string() + ": " + icc.message());
    std::vector<std::uint16_t> px(img.rgb.size());
    tbb::parallel_for(size_t(0), px.size(), [&](size_t i) {
        double v = std::clamp(double(img.rgb[i]), 0.0, 1.0);
        if (!linear) v = vc::srgbEncode(v);
        px[i] = std::uint16_t(std::lround(v * 65535.0));
    });
    return writeAtomically(path, [&](const std::filesystem::path& tmp) -> Result<void> {
        auto out = OIIO::ImageOutput::create("tif");
        if (!out) return makeError(path.string() + ": no TIFF writer");
        OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::UINT16);
        spec.attribute("ICCProfile", OIIO::TypeDesc(OIIO::TypeDesc::UINT8, int(icc->size())), icc->data());
        spec.attribute("oiio:ColorSpace", linear ? "Linear" : "sRGB");
        spec.attribute("compression", "zip");
        spec.attribute("Software", "vitrine color apply");
        if (!out->open(tmp.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT16, px.data()) || !out->close())
            return makeError(path.string() + ": cannot write TIFF: " + out->geterror());
        return {};
    });
}

Result<std::vector<std::filesystem::path>> applyProfile(const ColourProfile& profile,
                                                        const std::vector<std::filesystem::path>& images,
                                                        const std::filesystem::path& outDir,
                                                        const ApplySettings& settings) {
    if (images.empty()) return makeError("colour apply: no images given");
    std::error_code ec;
    std::filesystem::create_directories(outDir, ec);
    if (!std::filesystem::is_directory(outDir, ec)) return makeError(outDir.string() + ": cannot create the output folder");
    std::vector<std::filesystem::path> outputs;
    std::set<std::string> stems;
    for (const auto& p : images) {
        if (!stems.insert(p.stem().string()).second)
            return makeError(p.string() + ": another input has the same name; its output would be overwritten");
        outputs.push_back(outDir / (p.stem().string() + ".tif"));
    }
    InputSettings in;
    in.encoding = settings.encoding.value_or(profile.encoding);
    std::atomic<bool> failed{false};
    std::atomic<int> done{0};
    std::mutex mutex;
    std::string firstError;
    tbb::parallel_for(size_t(0), images.size(), [&](size_t i) {
        if (failed) return;
        auto fail = [&](const std::string& message) {
            std::lock_guard lock(mutex);
            if (!failed.exchange(true)) firstError = message;
        };
        auto img = readCameraImage(images[i], in);
        if (!img) return fail(img.message());
        const LinearImage corrected = applyModel(img->image, profile.model);
        if (auto ok = writeCorrectedTiff(outputs[i], corrected, settings.linearOutput); !ok) return fail(ok.message());
        if (settings.progress) settings.progress("color apply", double(++done) / double(images.size()));
    });
    if (failed) return makeError(firstError);
    return outputs;
}

} // namespace vitrine::pipeline::colour
