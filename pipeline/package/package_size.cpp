// A package's file sizes and the web download of its levels (package_size.h).
#include "vitrine/pipeline/package/package_size.h"

#include "vitrine/atomic_file.h"

#include <nlohmann/json.hpp>

#include <cstring>

namespace vitrine::pipeline::package {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::uint32_t le32(const char* p) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = v << 8 | std::uint8_t(p[i]);
    return v;
}

// The JSON chunk of a .glb (glTF 2.0 §4.4: a 12-byte header, then chunk 0, whose type is "JSON").
Result<json> glbJson(const fs::path& glb) {
    auto bytes = readFile(glb, size_t(1) << 30);
    if (!bytes) return bytes.error();
    const std::vector<char>& b = *bytes;
    if (b.size() < 20 || std::memcmp(b.data(), "glTF", 4) != 0) return makeError(glb.string() + ": not a binary glTF (.glb) file");
    const std::uint32_t length = le32(b.data() + 12);
    if (std::memcmp(b.data() + 16, "JSON", 4) != 0 || length > b.size() - 20)
        return makeError(glb.string() + ": the first chunk is not a JSON chunk within the file");
    json j = json::parse(b.begin() + 20, b.begin() + 20 + length, nullptr, false);
    if (j.is_discarded() || !j.is_object()) return makeError(glb.string() + ": its JSON chunk does not parse");
    return j;
}

Result<WebDownload> webDownload(const fs::path& dir, const std::string& lod) {
    WebDownload w;
    w.lod = lod;
    w.glb = "derived/" + lod + ".glb";
    const fs::path glb = dir / w.glb;
    std::error_code ec;
    w.files[w.glb] = fs::file_size(glb, ec);
    if (ec) return makeError(glb.string() + ": " + ec.message());
    auto j = glbJson(glb);
    if (!j) return j.error();
    if (j->contains("images") && (*j)["images"].is_array())
        for (const json& image : (*j)["images"]) {
            if (!image.contains("extras") || !image["extras"].is_object() || !image["extras"].contains("vitrine_ktx2")) continue;
            const json& uri = image["extras"]["vitrine_ktx2"];
            if (!uri.is_string()) continue;
            // The URI is relative to the glb's folder (docs/gltf-extensions.md); named package-relative.
            const fs::path file = (glb.parent_path() / uri.get<std::string>()).lexically_normal();
            const std::uint64_t bytes = fs::file_size(file, ec);
            if (ec) return makeError(glb.string() + ": names " + uri.get<std::string>() + ", which is not in the package (" + ec.message() + ")");
            w.files[file.lexically_relative(dir).generic_string()] = bytes;
        }
    for (const auto& [name, bytes] : w.files) w.bytes += bytes;
    return w;
}

} // namespace

Result<PackageSize> measurePackage(const fs::path& dir, const std::vector<std::string>& webLods) {
    PackageSize s;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (!name.empty() && name[0] == '.') {
            if (it->is_directory()) it.disable_recursion_pending();
            continue;
        }
        if (!it->is_regular_file()) continue;
        const std::string rel = it->path().lexically_relative(dir).generic_string();
        if (rel == "report.json" || rel == "report.html") continue;
        const std::uint64_t bytes = it->file_size(ec);
        if (ec) break;
        s.files[rel] = bytes;
        s.totalBytes += bytes;
    }
    if (ec) return makeError(dir.string() + ": cannot measure the package: " + ec.message());
    for (const std::string& lod : webLods) {
        if (!fs::is_regular_file(dir / "derived" / (lod + ".glb"))) continue;
        auto w = webDownload(dir, lod);
        if (!w) return w.error();
        s.web.push_back(std::move(*w));
    }
    return s;
}

std::string packageSizeJson(const PackageSize& s) {
    json web = json::object();
    for (const WebDownload& w : s.web) web[w.lod] = {{"glb", w.glb}, {"files", w.files}, {"total_bytes", w.bytes}};
    return json{{"files", s.files},
                {"total_bytes", s.totalBytes},
                {"not_counted", "report.json, report.html and the manifest (written after the measurement)"},
                {"web", web}}
        .dump(2);
}

} // namespace vitrine::pipeline::package
