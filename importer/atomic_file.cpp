#include "vitrine/atomic_file.h"

#include <fstream>
#include <unistd.h>

namespace vitrine {

Result<void> writeAtomically(const std::filesystem::path& path,
                             const std::function<Result<void>(const std::filesystem::path& tmp)>& write) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec)) {
        fs::create_directories(dir, ec);
        if (ec) return makeError(path.string() + ": cannot create folder " + dir.string() + ": " + ec.message());
    }
    const fs::path tmp = dir / ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                                path.extension().string());
    Result<void> r = write(tmp);
    if (!r) {
        fs::remove(tmp, ec);
        return r;
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp, ec);
        return makeError(path.string() + ": cannot rename temporary file into place: " + ec.message());
    }
    return {};
}

Result<void> writeFileAtomically(const std::filesystem::path& path, std::span<const char> bytes) {
    return writeAtomically(path, [&](const std::filesystem::path& tmp) -> Result<void> {
        std::ofstream f(tmp, std::ios::binary);
        f.write(bytes.data(), std::streamsize(bytes.size()));
        f.close();
        if (!f) return makeError(path.string() + ": write failed (disk full or no permission?)");
        return {};
    });
}

Result<std::vector<char>> readFile(const std::filesystem::path& path, size_t maxBytes) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return makeError(path.string() + ": no such file");
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) return makeError(path.string() + ": cannot stat: " + ec.message());
    if (size > maxBytes)
        return makeError(path.string() + ": file is " + std::to_string(size) + " bytes, over the limit of " +
                         std::to_string(maxBytes));
    std::vector<char> data(size);
    std::ifstream f(path, std::ios::binary);
    if (!f.read(data.data(), std::streamsize(size))) return makeError(path.string() + ": read failed");
    return data;
}

} // namespace vitrine
