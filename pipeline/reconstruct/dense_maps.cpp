// The dense workspace's files: depth and normal maps in COLMAP's format (src/mvs/mat.h, Mat<T>::Read
// and Write: "W&H&C&" in ASCII, then W*H*C little-endian float32, channel-planar), stereo/fusion.cfg
// (src/mvs/fusion.cc reads one image name per line), and the binary PLY that stereo_fusion writes
// (src/util/ply.cc, WriteBinaryPlyPoints).
#include "vitrine/pipeline/reconstruct/workspace.h"

#include "vitrine/atomic_file.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vitrine::pipeline::reconstruct {
namespace {

static_assert(std::endian::native == std::endian::little, "the map files are little-endian; a big-endian host would need byte swaps");

// One "N&" field of the header at `pos`; advances past the '&'.
bool headerField(const std::vector<char>& b, size_t* pos, long long* v) {
    const size_t start = *pos;
    while (*pos < b.size() && *pos - start < 12 && b[*pos] >= '0' && b[*pos] <= '9') ++*pos;
    if (*pos == start || *pos >= b.size() || b[*pos] != '&') return false;
    std::from_chars(b.data() + start, b.data() + *pos, *v);
    ++*pos;
    return true;
}

} // namespace

Result<DenseMap> readDenseMap(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return makeError(path.string() + ": missing (expected a COLMAP depth or normal map)");
    const size_t maxBytes = 64 + size_t(kMaxMapSide) * kMaxMapSide * 4 * sizeof(float);
    auto bytes = readFile(path, maxBytes);
    if (!bytes) return bytes.error();
    const std::vector<char>& b = *bytes;
    size_t pos = 0;
    long long w = 0, h = 0, c = 0;
    if (!headerField(b, &pos, &w) || !headerField(b, &pos, &h) || !headerField(b, &pos, &c))
        return makeError(path.string() + ": not a COLMAP map file (expected a header WIDTH&HEIGHT&CHANNELS&)");
    if (w < 1 || h < 1 || w > kMaxMapSide || h > kMaxMapSide)
        return makeError(path.string() + ": map size " + std::to_string(w) + "x" + std::to_string(h) + " is outside 1.." + std::to_string(kMaxMapSide));
    if (c < 1 || c > 4) return makeError(path.string() + ": " + std::to_string(c) + " channels (a depth map has 1, a normal map 3)");
    const size_t n = size_t(w) * size_t(h) * size_t(c);
    if (b.size() - pos != n * sizeof(float))
        return makeError(path.string() + ": " + std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(c) + " needs " +
                         std::to_string(n * sizeof(float)) + " bytes of data after the header; the file has " + std::to_string(b.size() - pos));
    DenseMap m;
    m.width = int(w), m.height = int(h), m.channels = int(c);
    m.data.resize(n);
    std::memcpy(m.data.data(), b.data() + pos, n * sizeof(float));
    for (size_t i = 0; i < n; ++i)
        if (!std::isfinite(m.data[i])) {
            const size_t plane = size_t(w) * size_t(h);
            return makeError(path.string() + ": value at column " + std::to_string(i % size_t(w)) + ", row " + std::to_string((i % plane) / size_t(w)) +
                             ", channel " + std::to_string(i / plane) + " is not finite");
        }
    return m;
}

Result<void> writeDenseMap(const std::filesystem::path& path, const DenseMap& map) {
    if (map.width < 1 || map.height < 1 || map.width > kMaxMapSide || map.height > kMaxMapSide || map.channels < 1 || map.channels > 4)
        return makeError(path.string() + ": cannot write a " + std::to_string(map.width) + "x" + std::to_string(map.height) + "x" +
                         std::to_string(map.channels) + " map");
    const size_t n = size_t(map.width) * size_t(map.height) * size_t(map.channels);
    if (map.data.size() != n) return makeError(path.string() + ": the map holds " + std::to_string(map.data.size()) + " values, not W*H*C = " + std::to_string(n));
    for (float v : map.data)
        if (!std::isfinite(v)) return makeError(path.string() + ": the map has non-finite values");
    const std::string header = std::to_string(map.width) + "&" + std::to_string(map.height) + "&" + std::to_string(map.channels) + "&";
    std::vector<char> bytes(header.size() + n * sizeof(float));
    std::memcpy(bytes.data(), header.data(), header.size());
    std::memcpy(bytes.data() + header.size(), map.data.data(), n * sizeof(float));
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) return makeError(path.parent_path().string() + ": cannot create the folder: " + ec.message());
    return writeFileAtomically(path, std::span<const char>(bytes));
}

std::filesystem::path depthMapPath(const std::filesystem::path& workspace, const std::string& image, const std::string& kind) {
    return workspace / "stereo" / "depth_maps" / (image + "." + kind + ".bin");
}
std::filesystem::path normalMapPath(const std::filesystem::path& workspace, const std::string& image, const std::string& kind) {
    return workspace / "stereo" / "normal_maps" / (image + "." + kind + ".bin");
}

Result<std::vector<std::string>> readFusionConfig(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return makeError(path.string() + ": missing (expected stereo/fusion.cfg)");
    auto bytes = readFile(path, size_t(64) << 20);
    if (!bytes) return bytes.error();
    std::istringstream in(std::string(bytes->begin(), bytes->end()));
    std::vector<std::string> out;
    std::string line;
    size_t number = 0;
    while (std::getline(in, line)) {
        ++number;
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
        const size_t first = line.find_first_not_of(" \t");
        if (first == std::string::npos) continue;
        line = line.substr(first);
        for (unsigned char ch : line)
            if (ch < 0x20) return makeError(path.string() + ":" + std::to_string(number) + ": control character in an image name");
        out.push_back(line);
    }
    return out;
}

Result<void> writeFusionConfig(const std::filesystem::path& path, const std::vector<std::string>& images) {
    std::string text;
    for (const auto& name : images) {
        if (name.empty() || name.find('\n') != std::string::npos) return makeError(path.string() + ": image name '" + name + "' cannot be written");
        text += name + "\n";
    }
    return writeFileAtomically(path, std::string_view(text));
}

Result<std::vector<FusedPoint>> readFusedPly(const std::filesystem::path& path, size_t maxPoints) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(path.string() + ": cannot open the fused point cloud");
    std::string line;
    if (!std::getline(in, line) || line != "ply") return makeError(path.string() + ": not a PLY file");
    struct Prop {
        std::string name;
        int bytes = 0;
        bool isFloat = false, isUchar = false;
    };
    std::vector<Prop> props;
    long long count = -1;
    bool inVertex = false, binaryLE = false;
    for (int lines = 0; std::getline(in, line); ++lines) {
        if (lines > 200) return makeError(path.string() + ": PLY header longer than 200 lines");
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream ls(line);
        std::string key;
        ls >> key;
        if (key == "end_header") break;
        if (key == "format") {
            std::string f;
            ls >> f;
            binaryLE = f == "binary_little_endian";
        } else if (key == "element") {
            std::string name;
            long long n = -1;
            ls >> name >> n;
            if (inVertex || count >= 0) {
                if (n != 0) return makeError(path.string() + ": element '" + name + "' after the vertices (a fused point cloud has only vertices)");
            } else if (name == "vertex") {
                if (n < 0) return makeError(path.string() + ": bad vertex count");
                count = n;
                inVertex = true;
                continue;
            } else if (n != 0) {
                return makeError(path.string() + ": element '" + name + "' before the vertices");
            }
            inVertex = false;
        } else if (key == "property" && inVertex) {
            std::string type, name;
            ls >> type >> name;
            Prop p{name};
            if (type == "float" || type == "float32") p.bytes = 4, p.isFloat = true;
            else if (type == "double" || type == "float64") p.bytes = 8;
            else if (type == "uchar" || type == "uint8" || type == "char" || type == "int8") p.bytes = 1, p.isUchar = type == "uchar" || type == "uint8";
            else if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") p.bytes = 2;
            else if (type == "int" || type == "uint" || type == "int32" || type == "uint32") p.bytes = 4;
            else return makeError(path.string() + ": vertex property type '" + type + "' is not supported");
            props.push_back(p);
        }
    }
    if (line != "end_header") return makeError(path.string() + ": PLY header has no end_header");
    if (!binaryLE) return makeError(path.string() + ": expected format binary_little_endian (what colmap stereo_fusion writes)");
    if (count < 0) return makeError(path.string() + ": no vertex element");
    if (size_t(count) > maxPoints) return makeError(path.string() + ": " + std::to_string(count) + " points, more than the limit " + std::to_string(maxPoints));
    int offset = 0, stride = 0;
    int ox = -1, oy = -1, oz = -1, onx = -1, ony = -1, onz = -1, ored = -1, ogreen = -1, oblue = -1;
    for (const auto& p : props) {
        auto set = [&](const char* n, int* o, bool wantFloat) {
            if (p.name == n && (wantFloat ? p.isFloat : p.isUchar)) *o = offset;
        };
        set("x", &ox, true), set("y", &oy, true), set("z", &oz, true);
        set("nx", &onx, true), set("ny", &ony, true), set("nz", &onz, true);
        set("red", &ored, false), set("green", &ogreen, false), set("blue", &oblue, false);
        offset += p.bytes;
    }
    stride = offset;
    if (ox < 0 || oy < 0 || oz < 0) return makeError(path.string() + ": vertices need float x, y and z");
    const auto dataStart = in.tellg();
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec || dataStart < 0) return makeError(path.string() + ": cannot read its size");
    if (size - std::uintmax_t(dataStart) < std::uintmax_t(count) * std::uintmax_t(stride))
        return makeError(path.string() + ": truncated: " + std::to_string(count) + " vertices need " + std::to_string(std::uintmax_t(count) * std::uintmax_t(stride)) +
                         " bytes; the file has " + std::to_string(size - std::uintmax_t(dataStart)));
    std::vector<char> data(size_t(count) * size_t(stride));
    in.read(data.data(), std::streamsize(data.size()));
    if (!in) return makeError(path.string() + ": read error");
    std::vector<FusedPoint> out(static_cast<size_t>(count));
    auto f32 = [&](size_t i, int o) {
        float v;
        std::memcpy(&v, data.data() + i * size_t(stride) + size_t(o), 4);
        return v;
    };
    for (size_t i = 0; i < out.size(); ++i) {
        FusedPoint& p = out[i];
        p.position = {f32(i, ox), f32(i, oy), f32(i, oz)};
        if (onx >= 0 && ony >= 0 && onz >= 0) p.normal = {f32(i, onx), f32(i, ony), f32(i, onz)};
        if (ored >= 0 && ogreen >= 0 && oblue >= 0)
            p.rgb = {std::uint8_t(data[i * size_t(stride) + size_t(ored)]), std::uint8_t(data[i * size_t(stride) + size_t(ogreen)]),
                     std::uint8_t(data[i * size_t(stride) + size_t(oblue)])};
        if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(p.position.z) || !std::isfinite(p.normal.x) ||
            !std::isfinite(p.normal.y) || !std::isfinite(p.normal.z))
            return makeError(path.string() + ": vertex " + std::to_string(i) + " has non-finite values");
    }
    return out;
}

} // namespace vitrine::pipeline::reconstruct
