#pragma once
// What a package weighs (report.json `size`, docs/report.md): every file's bytes and their total, and the web
// download of a level: its .glb plus the KTX2 files its images name (images[i].extras.vitrine_ktx2,
// docs/gltf-extensions.md), which is what a web page showing that level fetches.
#include "vitrine/result.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vitrine::pipeline::package {

struct WebDownload {
    std::string lod;                             // "low"
    std::string glb;                             // "derived/low.glb", relative to the package
    std::map<std::string, std::uint64_t> files;  // the glb and each KTX2 it names, package-relative, bytes
    std::uint64_t bytes = 0;                     // their sum
};

struct PackageSize {
    std::map<std::string, std::uint64_t> files; // package-relative path -> bytes; report.json, report.html and
                                                // hidden files (the manifest) left out: they are written after
    std::uint64_t totalBytes = 0;
    std::vector<WebDownload> web;
};

// Measures `dir`; `webLods` are the levels whose download is summed (those without a derived/<lod>.glb are
// passed over). A glb that cannot be read, or that names a KTX2 file missing from the package, is an error
// naming the glb and the file.
Result<PackageSize> measurePackage(const std::filesystem::path& dir, const std::vector<std::string>& webLods);

// The `size` section of report.json.
std::string packageSizeJson(const PackageSize& size);

} // namespace vitrine::pipeline::package
