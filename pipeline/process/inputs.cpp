// What `vitrine process` was given (process.h, classifyInputs): one scan, or photographs. Decided from the
// paths alone, before anything is read or written, so that bad input exits 2 with nothing written.
#include "vitrine/pipeline/process/process.h"

#include <algorithm>
#include <cctype>
#include <set>

namespace vitrine::pipeline::process {

namespace fs = std::filesystem;

namespace {

std::string lowerExtension(const fs::path& p) {
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

} // namespace

bool isMeshFile(const fs::path& path) {
    const std::string e = lowerExtension(path);
    return e == ".ply" || e == ".obj" || e == ".stl" || e == ".glb" || e == ".gltf";
}

// What COLMAP's FreeImage reads and the reconstruction's photo checks accept (docs/reconstruct.md, "Flow" 1).
bool isPhotoFile(const fs::path& path) {
    const std::string e = lowerExtension(path);
    return e == ".jpg" || e == ".jpeg" || e == ".png" || e == ".tif" || e == ".tiff" || e == ".bmp" || e == ".ppm";
}

Result<Inputs> classifyInputs(std::span<const fs::path> args) {
    if (args.empty()) return makeError("expected a SCAN file or PHOTOS (files or folders of photos)");
    Inputs in;
    std::vector<fs::path> meshes;
    std::set<fs::path> seen;
    auto addPhoto = [&](const fs::path& p) -> Result<void> {
        std::error_code ec;
        const fs::path canonical = fs::weakly_canonical(p, ec);
        if (!seen.insert(ec ? p : canonical).second) return makeError(p.string() + ": the same photo is given twice");
        in.photos.push_back(p);
        return {};
    };
    for (const auto& a : args) {
        std::error_code ec;
        const auto status = fs::status(a, ec);
        if (ec || !fs::exists(status)) return makeError(a.string() + ": no such file or folder");
        if (fs::is_directory(status)) {
            std::vector<fs::path> found;
            for (const auto& e : fs::directory_iterator(a, ec))
                if (e.is_regular_file() && isPhotoFile(e.path())) found.push_back(e.path());
            if (ec) return makeError(a.string() + ": cannot list the folder: " + ec.message());
            if (found.empty())
                return makeError(a.string() + ": a folder without photos (.jpg, .jpeg, .png, .tif, .tiff, .bmp, .ppm); its subfolders are not searched");
            std::sort(found.begin(), found.end()); // COLMAP's sequential matcher takes them in name order
            for (const auto& p : found)
                if (auto r = addPhoto(p); !r) return r.error();
            continue;
        }
        if (!fs::is_regular_file(status)) return makeError(a.string() + ": not a regular file or a folder");
        if (isMeshFile(a)) meshes.push_back(a);
        else if (isPhotoFile(a)) {
            if (auto r = addPhoto(a); !r) return r.error();
        } else
            return makeError(a.string() + ": neither a scan (.ply, .obj, .stl, .glb, .gltf) nor a photo (.jpg, .png, .tif, .bmp, .ppm)");
    }
    if (!meshes.empty() && !in.photos.empty())
        return makeError(meshes.front().string() + ": a scan given with photos (" + in.photos.front().string() +
                         "): give either one SCAN or the PHOTOS of one artefact");
    if (meshes.size() > 1) return makeError(meshes[1].string() + ": a second scan; vitrine process takes one SCAN (or PHOTOS)");
    if (meshes.size() == 1) {
        in.kind = Inputs::Kind::Scan;
        in.scan = meshes.front();
    } else {
        in.kind = Inputs::Kind::Photos;
    }
    return in;
}

} // namespace vitrine::pipeline::process
