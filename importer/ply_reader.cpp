// PLY reader (Turk 1994, "The PLY Polygon File Format"): ascii, binary_little_endian and
// binary_big_endian. The whole file is read into memory and parsed in one pass per element, which
// loads a multi-million-triangle scan in about a second.
#include "vitrine/atomic_file.h"
#include "vitrine/checked.h"
#include "vitrine/colour.h"
#include "vitrine/mesh_readers.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>

namespace vitrine {
namespace {

enum class Type { I8, U8, I16, U16, I32, U32, F32, F64, Invalid };

Type parseType(std::string_view s) {
    if (s == "char" || s == "int8") return Type::I8;
    if (s == "uchar" || s == "uint8") return Type::U8;
    if (s == "short" || s == "int16") return Type::I16;
    if (s == "ushort" || s == "uint16") return Type::U16;
    if (s == "int" || s == "int32") return Type::I32;
    if (s == "uint" || s == "uint32") return Type::U32;
    if (s == "float" || s == "float32") return Type::F32;
    if (s == "double" || s == "float64") return Type::F64;
    return Type::Invalid;
}
size_t typeSize(Type t) {
    switch (t) {
    case Type::I8: case Type::U8: return 1;
    case Type::I16: case Type::U16: return 2;
    case Type::I32: case Type::U32: case Type::F32: return 4;
    case Type::F64: return 8;
    default: return 0;
    }
}

struct Property {
    std::string name;
    Type type = Type::Invalid;
    bool list = false;
    Type countType = Type::Invalid;
};
struct Element {
    std::string name;
    size_t count = 0;
    std::vector<Property> props;
};
enum class Format { Ascii, Little, Big };

std::vector<std::string_view> splitWords(std::string_view line) {
    std::vector<std::string_view> w;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        size_t j = i;
        while (j < line.size() && !(line[j] == ' ' || line[j] == '\t' || line[j] == '\r')) ++j;
        if (j > i) w.push_back(line.substr(i, j - i));
        i = j;
    }
    return w;
}

// Sequential reader over the body, for either encoding. Errors are sticky: check ok() at the end.
class Body {
public:
    Body(const char* p, const char* end, Format f) : m_p(p), m_end(end), m_format(f) {}
    bool ok() const { return m_ok; }
    bool atEnd() { if (m_format == Format::Ascii) skipSpace(); return m_p >= m_end; }
    const char* where() const { return m_p; }
    size_t remaining() const { return size_t(m_end - m_p); }

    double read(Type t) {
        if (m_format == Format::Ascii) return readAscii(t);
        const size_t n = typeSize(t);
        if (size_t(m_end - m_p) < n) { m_ok = false; m_p = m_end; return 0; }
        unsigned char b[8];
        std::memcpy(b, m_p, n);
        m_p += n;
        if (m_format == Format::Big) for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
        switch (t) {
        case Type::I8: return double(std::int8_t(b[0]));
        case Type::U8: return double(b[0]);
        case Type::I16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
        case Type::U16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
        case Type::I32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
        case Type::U32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
        case Type::F32: { float v; std::memcpy(&v, b, 4); return v; }
        case Type::F64: { double v; std::memcpy(&v, b, 8); return v; }
        default: m_ok = false; return 0;
        }
    }

private:
    void skipSpace() {
        while (m_p < m_end && (*m_p == ' ' || *m_p == '\t' || *m_p == '\r' || *m_p == '\n')) ++m_p;
    }
    double readAscii(Type t) {
        skipSpace();
        const char* b = m_p;
        while (m_p < m_end && !(*m_p == ' ' || *m_p == '\t' || *m_p == '\r' || *m_p == '\n')) ++m_p;
        if (b == m_p) { m_ok = false; return 0; }
        if (*b == '+') ++b;
        double v = 0;
        if (t == Type::F32 || t == Type::F64) {
            auto [ptr, ec] = std::from_chars(b, m_p, v);
            if (ec != std::errc() || ptr != m_p) m_ok = false;
        } else {
            long long i = 0;
            auto [ptr, ec] = std::from_chars(b, m_p, i);
            if (ec != std::errc() || ptr != m_p) m_ok = false;
            v = double(i);
        }
        return v;
    }
    const char* m_p;
    const char* m_end;
    Format m_format;
    bool m_ok = true;
};

int findProp(const Element& e, std::initializer_list<const char*> names) {
    for (const char* n : names)
        for (size_t i = 0; i < e.props.size(); ++i)
            if (e.props[i].name == n && !e.props[i].list) return int(i);
    return -1;
}

} // namespace

Result<asset::Scene> readPly(const std::filesystem::path& path, const MeshReadOptions& options) {
    const std::string name = path.string();
    auto fail = [&](const std::string& what) -> Result<asset::Scene> { return makeError(name + ": " + what); };
    if (!(options.unitToMm > 0) || !std::isfinite(options.unitToMm)) return fail("unit scale must be positive");
    auto data = readFile(path, options.maxFileBytes);
    if (!data) return data.error();
    const std::vector<char>& d = *data;
    if (d.empty()) return fail("empty file");
    const std::string_view text(d.data(), d.size());
    if (text.substr(0, 3) != "ply") return fail("not a PLY file (no 'ply' magic)");

    // Header: lines up to end_header.
    size_t pos = 0;
    Format format = Format::Ascii;
    bool haveFormat = false;
    std::vector<Element> elements;
    size_t lineNo = 0;
    while (true) {
        const size_t nl = text.find('\n', pos);
        if (nl == std::string_view::npos) return fail("header has no end_header line (truncated?)");
        const std::string_view line = text.substr(pos, nl - pos);
        pos = nl + 1;
        ++lineNo;
        const auto w = splitWords(line);
        if (w.empty()) continue;
        auto bad = [&](const std::string& what) { return fail("header line " + std::to_string(lineNo) + ": " + what); };
        if (w[0] == "end_header") break;
        if (w[0] == "ply" || w[0] == "comment" || w[0] == "obj_info") continue;
        if (w[0] == "format") {
            if (w.size() < 3) return bad("malformed format line");
            if (w[1] == "ascii") format = Format::Ascii;
            else if (w[1] == "binary_little_endian") format = Format::Little;
            else if (w[1] == "binary_big_endian") format = Format::Big;
            else return bad("unknown format '" + std::string(w[1]) + "'");
            haveFormat = true;
        } else if (w[0] == "element") {
            if (w.size() != 3) return bad("malformed element line");
            Element e;
            e.name = std::string(w[1]);
            unsigned long long c = 0;
            auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), c);
            if (ec != std::errc() || p != w[2].data() + w[2].size()) return bad("element count is not a number");
            // Every element takes at least one byte (binary) or character (ascii): a bigger count is a lie.
            if (c > d.size()) return bad("element '" + e.name + "' claims " + std::to_string(c) + " items, more than the file can hold");
            e.count = size_t(c);
            elements.push_back(std::move(e));
        } else if (w[0] == "property") {
            if (elements.empty()) return bad("property before any element");
            Property pr;
            if (w.size() == 5 && w[1] == "list") {
                pr.list = true;
                pr.countType = parseType(w[2]);
                pr.type = parseType(w[3]);
                pr.name = std::string(w[4]);
                if (pr.countType == Type::Invalid || pr.countType == Type::F32 || pr.countType == Type::F64)
                    return bad("bad list count type");
            } else if (w.size() == 3) {
                pr.type = parseType(w[1]);
                pr.name = std::string(w[2]);
            } else {
                return bad("malformed property line");
            }
            if (pr.type == Type::Invalid) return bad("unknown property type");
            elements.back().props.push_back(pr);
        } else {
            return bad("unknown header keyword '" + std::string(w[0]) + "'");
        }
    }
    if (!haveFormat) return fail("header has no format line");

    const Element* vertexEl = nullptr;
    const Element* faceEl = nullptr;
    for (const auto& e : elements) {
        if (e.name == "vertex") vertexEl = &e;
        if (e.name == "face") faceEl = &e;
    }
    if (!vertexEl || vertexEl->count == 0) return fail("no vertices");
    if (!faceEl || faceEl->count == 0) return fail("no faces (point clouds are not meshes)");
    const int ix = findProp(*vertexEl, {"x"}), iy = findProp(*vertexEl, {"y"}), iz = findProp(*vertexEl, {"z"});
    if (ix < 0 || iy < 0 || iz < 0) return fail("vertex element lacks x, y or z");
    const int inx = findProp(*vertexEl, {"nx"}), iny = findProp(*vertexEl, {"ny"}), inz = findProp(*vertexEl, {"nz"});
    const int ir = findProp(*vertexEl, {"red", "r", "diffuse_red"}), ig = findProp(*vertexEl, {"green", "g", "diffuse_green"}),
              ib = findProp(*vertexEl, {"blue", "b", "diffuse_blue"}), ia = findProp(*vertexEl, {"alpha", "a"});
    const int iu = findProp(*vertexEl, {"s", "u", "texture_u", "texture_s"}), iv = findProp(*vertexEl, {"t", "v", "texture_v", "texture_t"});
    int faceList = -1;
    for (size_t i = 0; i < faceEl->props.size(); ++i)
        if (faceEl->props[i].list && (faceEl->props[i].name == "vertex_indices" || faceEl->props[i].name == "vertex_index")) faceList = int(i);
    if (faceList < 0) return fail("face element has no vertex_indices list");
    const bool hasNormals = inx >= 0 && iny >= 0 && inz >= 0;
    const bool hasColours = ir >= 0 && ig >= 0 && ib >= 0;
    const bool hasUv = iu >= 0 && iv >= 0;

    // Every item takes at least its fixed properties' bytes (binary), or one character and a separator per
    // property (ascii, a list's count included), so the counts must fit in what follows the header:
    // the header's claims never size an allocation beyond what the file holds (issue 16).
    {
        const size_t left = d.size() - pos;
        size_t minBytes = 0;
        bool wraps = false;
        for (const auto& e : elements) {
            size_t per = 0;
            for (const auto& p : e.props) per += format == Format::Ascii ? 2 : p.list ? typeSize(p.countType) : typeSize(p.type);
            size_t bytes = 0;
            wraps |= !checkedMul(per, e.count, bytes) || !checkedAdd(minBytes, bytes, minBytes);
        }
        // ascii: the last value needs no separator after it
        if (wraps || (format == Format::Ascii ? minBytes > left + 1 : minBytes > left))
            return fail(std::string(format == Format::Ascii ? "truncated ascii PLY" : "truncated binary PLY") +
                        ": the header's element counts need at least " + (wraps ? std::string("2^64") : std::to_string(minBytes)) +
                        (format == Format::Ascii ? " characters" : " bytes") + " of data but only " + std::to_string(left) +
                        " follow the header");
    }

    asset::Primitive prim;
    Body body(d.data() + pos, d.data() + d.size(), format);
    std::vector<double> row;
    std::vector<std::uint32_t> poly;
    for (const auto& e : elements) {
        const bool isVertex = &e == vertexEl, isFace = &e == faceEl;
        if (isVertex) {
            prim.positions.resize(e.count);
            if (hasNormals) prim.normals.resize(e.count);
            if (hasColours) prim.colors.resize(e.count);
            if (hasUv) prim.uv0.resize(e.count);
        }
        row.assign(e.props.size(), 0.0);
        for (size_t i = 0; i < e.count; ++i) {
            for (size_t k = 0; k < e.props.size(); ++k) {
                const Property& p = e.props[k];
                if (!p.list) {
                    row[k] = body.read(p.type);
                    continue;
                }
                const double nd = body.read(p.countType);
                if (!body.ok()) break;
                if (nd < 0 || nd > 1e6) return fail("element '" + e.name + "' " + std::to_string(i) + ": list length " + formatNumber(nd) + " is absurd");
                const size_t n = size_t(nd);
                // Each entry takes its type's bytes (binary) or a character and a separator (ascii).
                if (format == Format::Ascii ? n > (body.remaining() + 1) / 2 : n > body.remaining() / typeSize(p.type))
                    return fail("element '" + e.name + "' " + std::to_string(i) + ": truncated: a list of " + std::to_string(n) +
                                " entries runs past the end of the file (" + std::to_string(body.remaining()) + " bytes left)");
                if (isFace && int(k) == faceList) {
                    poly.resize(n);
                    for (size_t j = 0; j < n; ++j) {
                        const double vi = body.read(p.type);
                        if (!(vi >= 0 && vi < double(vertexEl->count)))
                            return body.ok() ? fail("face " + std::to_string(i) + ": vertex index " + formatNumber(vi) +
                                                    " is out of range (" + std::to_string(vertexEl->count) + " vertices)")
                                             : fail("truncated data in face " + std::to_string(i));
                        poly[j] = std::uint32_t(vi);
                    }
                    if (n < 3) return fail("face " + std::to_string(i) + " has " + std::to_string(n) + " vertices");
                    for (size_t j = 1; j + 1 < n; ++j) { // fan triangulation
                        prim.indices.push_back(poly[0]);
                        prim.indices.push_back(poly[j]);
                        prim.indices.push_back(poly[j + 1]);
                    }
                    if (prim.indices.size() / 3 > options.maxTriangles) return fail("more triangles than the limit");
                } else {
                    for (size_t j = 0; j < n; ++j) body.read(p.type);
                }
            }
            if (!body.ok())
                return fail(std::string(format == Format::Ascii ? "malformed or truncated data" : "truncated binary data") + " in element '" +
                            e.name + "' " + std::to_string(i) + " of " + std::to_string(e.count));
            if (isVertex) {
                const glm::dvec3 pd(row[ix], row[iy], row[iz]);
                const glm::vec3 p(pd * options.unitToMm);
                if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                    return fail("vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
                prim.positions[i] = p;
                if (hasNormals) {
                    glm::vec3 n{float(row[inx]), float(row[iny]), float(row[inz])};
                    const float l = glm::length(n);
                    if (!std::isfinite(l)) return fail("vertex " + std::to_string(i) + " has a NaN normal");
                    prim.normals[i] = l > 0 ? n / l : glm::vec3(0, 0, 1);
                }
                if (hasColours) {
                    // Scanners store 8-bit sRGB-encoded colour; floats are taken as 0-1 of the same encoding.
                    const Property& pr = e.props[ir];
                    const double scale = pr.type == Type::U8 ? 1.0 / 255 : pr.type == Type::U16 ? 1.0 / 65535 : 1.0;
                    glm::vec4 c;
                    for (int ch = 0; ch < 3; ++ch)
                        c[ch] = float(colour::srgbDecode(std::clamp(row[ch == 0 ? ir : ch == 1 ? ig : ib] * scale, 0.0, 1.0)));
                    c.a = ia >= 0 ? float(std::clamp(row[ia] * scale, 0.0, 1.0)) : 1.0f;
                    prim.colors[i] = c;
                }
                if (hasUv) prim.uv0[i] = glm::vec2(float(row[iu]), 1.0f - float(row[iv])); // PLY/OBJ: v up; glTF: v down
            }
        }
    }
    if (prim.indices.empty()) return fail("no triangles");
    if (!hasNormals) prim.normals = asset::computeVertexNormals(prim.positions, prim.indices);
    return asset::sceneFromPrimitive(std::move(prim), path.stem().string(), name);
}

} // namespace vitrine
