// STL reader (binary and ASCII). The format (3D Systems, 1989) stores each triangle's three corners
// separately and a facet normal that many writers get wrong, so we ignore the stored normals, weld
// exactly coincident corners with a hash table and compute smooth area-weighted normals instead.
#include "vitrine/mesh_readers.h"

#include "vitrine/atomic_file.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>
#include <unordered_map>

namespace vitrine {
namespace {

struct CornerHash {
    size_t operator()(const glm::vec3& p) const {
        std::uint32_t b[3];
        std::memcpy(b, &p, sizeof b);
        // -0 and +0 compare equal but differ in bits: normalise them so they weld.
        for (auto& x : b) if (x == 0x80000000u) x = 0;
        std::uint64_t h = 1469598103934665603ull;
        for (auto x : b) h = (h ^ x) * 1099511628211ull;
        return size_t(h ^ (h >> 29));
    }
};

// Corners (3 per triangle, in file units) -> welded, scaled, indexed primitive.
Result<asset::Primitive> weldCorners(const std::vector<glm::vec3>& corners, double unitToMm, const std::string& name) {
    asset::Primitive prim;
    if (corners.empty()) return makeError(name + ": the file holds no triangles");
    std::unordered_map<glm::vec3, std::uint32_t, CornerHash> ids;
    ids.reserve(corners.size() / 4);
    prim.indices.reserve(corners.size());
    for (size_t i = 0; i < corners.size(); ++i) {
        const glm::vec3& c = corners[i];
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
            return makeError(name + ": triangle " + std::to_string(i / 3) + " has a NaN or infinite coordinate");
        auto [it, inserted] = ids.try_emplace(c, std::uint32_t(prim.positions.size()));
        if (inserted) prim.positions.push_back(c);
        prim.indices.push_back(it->second);
    }
    const float s = float(unitToMm);
    for (auto& p : prim.positions) {
        p *= s;
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            return makeError(name + ": a coordinate overflows after conversion to millimetres");
    }
    prim.normals = asset::computeVertexNormals(prim.positions, prim.indices);
    return prim;
}

Result<std::vector<glm::vec3>> readBinary(const std::vector<char>& data, const MeshReadOptions& options,
                                          const std::string& name) {
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4); // little endian on every platform we build for
    if (count > options.maxTriangles)
        return makeError(name + ": binary STL claims " + std::to_string(count) + " triangles, more than the limit of " +
                         std::to_string(options.maxTriangles));
    const size_t expected = 84 + size_t(count) * 50;
    if (data.size() < expected)
        return makeError(name + ": truncated binary STL: header says " + std::to_string(count) + " triangles (" +
                         std::to_string(expected) + " bytes) but the file has " + std::to_string(data.size()) + " bytes");
    if (data.size() > expected + 512) // some writers pad; more than that is not this file's data
        return makeError(name + ": binary STL has " + std::to_string(data.size() - expected) +
                         " bytes after the " + std::to_string(count) + " triangles its header declares");
    std::vector<glm::vec3> corners(size_t(count) * 3);
    for (size_t t = 0; t < count; ++t) {
        const char* rec = data.data() + 84 + t * 50 + 12; // skip the stored normal
        std::memcpy(&corners[t * 3], rec, 36);
    }
    return corners;
}

class AsciiParser {
public:
    AsciiParser(const std::vector<char>& d, std::string name) : m_p(d.data()), m_end(d.data() + d.size()), m_name(std::move(name)) {}

    Result<std::vector<glm::vec3>> parse(size_t maxTriangles) {
        std::vector<glm::vec3> corners;
        if (word() != "solid") return fail("does not start with 'solid'");
        skipLine(); // the solid's name, possibly several words
        while (true) {
            const std::string_view w = word();
            if (w.empty()) return fail("ends before 'endsolid' (truncated?)");
            if (w == "endsolid") break;
            if (w != "facet") return fail("expected 'facet' or 'endsolid', found '" + std::string(w) + "'");
            if (word() != "normal") return fail("expected 'normal' after 'facet'");
            glm::vec3 n;
            for (int k = 0; k < 3; ++k)
                if (!number(n[k])) return fail("facet normal needs three finite numbers");
            if (word() != "outer" || word() != "loop") return fail("expected 'outer loop'");
            for (int k = 0; k < 3; ++k) {
                const std::string_view v = word();
                if (v != "vertex")
                    return fail(v == "endloop" ? "a facet has fewer than 3 vertices" : "expected 'vertex', found '" + std::string(v) + "'");
                glm::vec3 c;
                for (int j = 0; j < 3; ++j)
                    if (!number(c[j])) return fail("vertex needs three finite numbers");
                corners.push_back(c);
            }
            const std::string_view e = word();
            if (e == "vertex") return fail("a facet has more than 3 vertices (STL facets are triangles)");
            if (e != "endloop") return fail("expected 'endloop'");
            if (word() != "endfacet") return fail("expected 'endfacet'");
            if (corners.size() / 3 > maxTriangles) return fail("more triangles than the limit");
        }
        return corners;
    }

private:
    Error fail(const std::string& what) const {
        return makeError(m_name + ": ASCII STL line " + std::to_string(m_line) + ": " + what);
    }
    void skipSpace() {
        while (m_p < m_end && (*m_p == ' ' || *m_p == '\t' || *m_p == '\r' || *m_p == '\n')) {
            if (*m_p == '\n') ++m_line;
            ++m_p;
        }
    }
    void skipLine() {
        while (m_p < m_end && *m_p != '\n') ++m_p;
    }
    std::string_view word() {
        skipSpace();
        const char* b = m_p;
        while (m_p < m_end && !(*m_p == ' ' || *m_p == '\t' || *m_p == '\r' || *m_p == '\n')) ++m_p;
        return {b, size_t(m_p - b)};
    }
    bool number(float& out) {
        // A token, not from_chars on the raw buffer: "vertex 1 0" followed by "endloop" must fail.
        const std::string_view w = word();
        if (w.empty() || w[0] == 'e' || w[0] == 'v') return false;
        const char* b = w.data();
        if (*b == '+') ++b;
        auto [ptr, ec] = std::from_chars(b, w.data() + w.size(), out);
        return ec == std::errc() && ptr == w.data() + w.size() && std::isfinite(out);
    }
    const char* m_p;
    const char* m_end;
    std::string m_name;
    size_t m_line = 1;
};

} // namespace

Result<asset::Scene> readStl(const std::filesystem::path& path, const MeshReadOptions& options) {
    const std::string name = path.string();
    if (!(options.unitToMm > 0) || !std::isfinite(options.unitToMm)) return makeError(name + ": unit scale must be positive");
    auto data = readFile(path, options.maxFileBytes);
    if (!data) return data.error();
    const std::vector<char>& d = *data;
    if (d.empty()) return makeError(name + ": empty file");
    bool binary = false;
    if (d.size() >= 84) {
        std::uint32_t count = 0;
        std::memcpy(&count, d.data() + 80, 4);
        const bool sizeMatches = 84 + size_t(count) * 50 == d.size();
        const bool startsSolid = d.size() >= 5 && std::memcmp(d.data(), "solid", 5) == 0;
        // "solid" headers are common in binary files too; the size match decides.
        binary = sizeMatches || !startsSolid;
    }
    std::vector<glm::vec3> corners;
    if (binary) {
        auto c = readBinary(d, options, name);
        if (!c) return c.error();
        corners = std::move(*c);
    } else {
        auto c = AsciiParser(d, name).parse(options.maxTriangles);
        if (!c) return c.error();
        corners = std::move(*c);
    }
    auto prim = weldCorners(corners, options.unitToMm, name);
    if (!prim) return prim.error();
    return asset::sceneFromPrimitive(std::move(*prim), path.stem().string(), name);
}

} // namespace vitrine
