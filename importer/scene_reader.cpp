// readScene(): one entry point for every scan format, chosen by the file's extension.
#include "vitrine/gltf_reader.h"
#include "vitrine/mesh_readers.h"

#include <algorithm>
#include <cctype>

namespace vitrine {

Result<double> unitToMm(const std::string& unit) {
    if (unit == "mm") return 1.0;
    if (unit == "cm") return 10.0;
    if (unit == "m") return 1000.0;
    if (unit == "in") return 25.4;
    return makeError("unknown unit '" + unit + "' (expected mm, cm, m or in)");
}

Result<asset::Scene> readScene(const std::filesystem::path& path, const MeshReadOptions& options) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return makeError(path.string() + ": no such file");
    if (ext == ".stl") return readStl(path, options);
    if (ext == ".ply") return readPly(path, options);
    if (ext == ".obj") return readObj(path, options);
    if (ext == ".gltf" || ext == ".glb") {
        GltfReadOptions g;
        g.maxFileBytes = options.maxFileBytes;
        g.maxTotalTriangles = options.maxTriangles;
        g.loadImages = options.loadImages;
        auto scene = readGltf(path, g);
        if (!scene) return scene;
        // glTF is in metres by specification and readGltf already converted to mm; --units does not apply.
        size_t triangles = 0;
        for (const auto& m : scene->meshes)
            for (const auto& p : m.primitives) triangles += p.triangleCount();
        if (triangles == 0) return makeError(path.string() + ": the glTF file holds no triangle mesh");
        return scene;
    }
    return makeError(path.string() + ": unknown scan format '" + ext + "' (expected .stl, .ply, .obj, .gltf or .glb)");
}

} // namespace vitrine
