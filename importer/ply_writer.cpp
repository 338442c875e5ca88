// PLY writer (Turk 1994). Little-endian binary by default: an exact copy of the numbers, and about
// five times smaller and faster than ASCII.
#include "vitrine/ply_writer.h"

#include "vitrine/atomic_file.h"
#include "vitrine/colour.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace vitrine {
namespace {
template <typename T> void put(std::string& out, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.append(b, sizeof(T));
}
std::uint8_t to8(float linear) {
    return std::uint8_t(std::lround(std::clamp(colour::srgbEncode(std::clamp(double(linear), 0.0, 1.0)), 0.0, 1.0) * 255.0));
}
} // namespace

Result<void> writePly(const std::filesystem::path& path, const asset::Primitive& p, const PlyWriteOptions& o,
                      const std::vector<glm::dvec3>* precise) {
    const std::string name = path.string();
    const size_t n = p.positions.size();
    if (precise && precise->size() != n) return makeError(name + ": precise positions do not match the vertex count");
    for (auto i : p.indices)
        if (i >= n) return makeError(name + ": index out of range");
    const bool normals = p.normals.size() == n, colours = p.colors.size() == n, uvs = p.uv0.size() == n;
    std::string out;
    {
        std::ostringstream h;
        h << "ply\nformat " << (o.binary ? "binary_little_endian" : "ascii") << " 1.0\n";
        if (!o.comment.empty()) h << "comment " << o.comment << "\n";
        const char* ft = o.doublePositions ? "double" : "float";
        h << "element vertex " << n << "\nproperty " << ft << " x\nproperty " << ft << " y\nproperty " << ft << " z\n";
        if (normals) h << "property float nx\nproperty float ny\nproperty float nz\n";
        if (colours) h << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n";
        if (uvs) h << "property float s\nproperty float t\n";
        h << "element face " << p.indices.size() / 3 << "\nproperty list uchar uint vertex_indices\nend_header\n";
        out = h.str();
    }
    if (o.binary) {
        out.reserve(out.size() + n * 48 + p.indices.size() * 5);
        for (size_t i = 0; i < n; ++i) {
            const glm::dvec3 q = (precise ? (*precise)[i] : glm::dvec3(p.positions[i])) * o.mmToUnit;
            for (int k = 0; k < 3; ++k) o.doublePositions ? put(out, q[k]) : put(out, float(q[k]));
            if (normals) for (int k = 0; k < 3; ++k) put(out, p.normals[i][k]);
            if (colours) {
                for (int k = 0; k < 3; ++k) put(out, to8(p.colors[i][k]));
                put(out, std::uint8_t(std::lround(std::clamp(p.colors[i].a, 0.0f, 1.0f) * 255.0f)));
            }
            if (uvs) { put(out, p.uv0[i].x); put(out, 1.0f - p.uv0[i].y); }
        }
        for (size_t t = 0; t + 2 < p.indices.size(); t += 3) {
            put(out, std::uint8_t(3));
            for (int k = 0; k < 3; ++k) put(out, p.indices[t + k]);
        }
    } else {
        std::ostringstream s;
        s << std::setprecision(17);
        for (size_t i = 0; i < n; ++i) {
            const glm::dvec3 q = (precise ? (*precise)[i] : glm::dvec3(p.positions[i])) * o.mmToUnit;
            s << q.x << ' ' << q.y << ' ' << q.z;
            if (normals) s << ' ' << p.normals[i].x << ' ' << p.normals[i].y << ' ' << p.normals[i].z;
            if (colours) s << ' ' << int(to8(p.colors[i].r)) << ' ' << int(to8(p.colors[i].g)) << ' ' << int(to8(p.colors[i].b)) << ' '
                           << std::lround(std::clamp(p.colors[i].a, 0.0f, 1.0f) * 255.0f);
            if (uvs) s << ' ' << p.uv0[i].x << ' ' << 1.0f - p.uv0[i].y;
            s << '\n';
        }
        for (size_t t = 0; t + 2 < p.indices.size(); t += 3) s << "3 " << p.indices[t] << ' ' << p.indices[t + 1] << ' ' << p.indices[t + 2] << '\n';
        out += s.str();
    }
    return writeFileAtomically(path, std::span<const char>(out.data(), out.size()));
}

} // namespace vitrine
