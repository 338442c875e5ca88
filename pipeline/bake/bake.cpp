// bakeMaps: validation, then rays -> level-0 maps -> dilation -> mip chains (docs/bake.md).
#include "bake_internal.h"
#include "vitrine/colour.h"
#include "vitrine/pipeline/bake/mips.h"
#include "vitrine/tangents.h"

#include <chrono>
#include <cmath>
#include <string>

namespace vitrine::pipeline::bake {
namespace {

bool finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::vec2& v) {
    return std::isfinite(v.x) && std::isfinite(v.y);
}

Result<void> validate(const master::TriMesh& m, const asset::Primitive& d, const BakeSettings& s) {
    if (s.size < 1 || s.size > 16384)
        return makeError("bake: size " + std::to_string(s.size) + " is outside 1..16384");
    if (s.supersample < 1 || s.supersample > 4)
        return makeError("bake: supersample " + std::to_string(s.supersample) + " is outside 1..4");
    if (!(s.maxDistanceRel > 0) || !std::isfinite(s.maxDistanceRel))
        return makeError("bake: maxDistanceRel must be a positive number");
    if (!(s.ambiguityRel >= 0) || !std::isfinite(s.ambiguityRel))
        return makeError("bake: ambiguityRel must be >= 0");
    if (!(s.occlusionDistanceRel > 0) || !std::isfinite(s.occlusionDistanceRel))
        return makeError("bake: occlusionDistanceRel must be a positive number");
    if (s.dilatePx < 0) return makeError("bake: dilatePx must be >= 0");
    if (s.normalBits != 8 && s.normalBits != 16)
        return makeError("bake: normalBits must be 8 or 16, not " + std::to_string(s.normalBits));
    if (s.occlusionRays < 0) return makeError("bake: occlusionRays must be >= 0");
    if (!(s.material.glossiness >= 0 && s.material.glossiness <= 1))
        return makeError("bake: material '" + s.material.name + "': glossiness outside [0,1]");
    if (!finite(s.material.baseColor))
        return makeError("bake: material '" + s.material.name + "': base colour is not finite");

    if (m.faces.empty()) return makeError("bake: the master has no triangles");
    for (size_t i = 0; i < m.positions.size(); ++i)
        if (!finite(m.positions[i]))
            return makeError("bake: master vertex " + std::to_string(i) + " is not finite");
    for (size_t f = 0; f < m.faces.size(); ++f)
        for (auto v : m.faces[f])
            if (v >= m.positions.size())
                return makeError("bake: master face " + std::to_string(f) + " indexes vertex " +
                                 std::to_string(v) + " of " + std::to_string(m.positions.size()));
    if (!m.colors.empty() && !m.hasColors())
        return makeError("bake: the master has " + std::to_string(m.colors.size()) + " colours for " +
                         std::to_string(m.positions.size()) + " vertices");
    if (!(master::bounds(m).diagonal() > 0)) return makeError("bake: the master's bounding box is a point");

    const size_t n = d.positions.size();
    if (d.indices.empty() || d.indices.size() % 3)
        return makeError("bake: the derived model has no triangles (" + std::to_string(d.indices.size()) +
                         " indices)");
    if (d.uv0.size() != n)
        return makeError("bake: the derived model has " + std::to_string(d.uv0.size()) + " UVs (uv0) for " +
                         std::to_string(n) + " vertices; it must be parameterised first");
    if (!d.normals.empty() && d.normals.size() != n)
        return makeError("bake: the derived model has " + std::to_string(d.normals.size()) + " normals for " +
                         std::to_string(n) + " vertices");
    for (size_t i = 0; i < n; ++i) {
        if (!finite(d.positions[i]))
            return makeError("bake: derived vertex " + std::to_string(i) + " position is not finite");
        if (!finite(d.uv0[i]))
            return makeError("bake: derived vertex " + std::to_string(i) + " UV is not finite");
        if (!d.normals.empty() && (!finite(d.normals[i]) || glm::length(d.normals[i]) < 1e-6f))
            return makeError("bake: derived vertex " + std::to_string(i) +
                             " normal is not a finite non-zero vector");
    }
    if (!d.tangents.empty() && d.tangents.size() != n)
        return makeError("bake: the derived model has " + std::to_string(d.tangents.size()) +
                         " tangents for " + std::to_string(n) + " vertices");
    for (size_t i = 0; i < d.tangents.size(); ++i)
        if (!finite(glm::vec3(d.tangents[i])) || !std::isfinite(d.tangents[i].w))
            return makeError("bake: derived vertex " + std::to_string(i) + " tangent is not finite");
    for (size_t i = 0; i < d.indices.size(); ++i)
        if (d.indices[i] >= n)
            return makeError("bake: derived index " + std::to_string(i) + " = " +
                             std::to_string(d.indices[i]) + " is out of range (" + std::to_string(n) +
                             " vertices)");
    return {};
}

} // namespace

Result<BakedMaps> bakeMaps(const master::TriMesh& master, const asset::Primitive& derivedIn,
                           const BakeSettings& s, const ProgressFn& progress) {
    const auto start = std::chrono::steady_clock::now();
    if (auto r = validate(master, derivedIn, s); !r) return r.error();
    asset::Primitive derived = derivedIn;
    if (derived.normals.empty())
        derived.normals = asset::computeVertexNormals(derived.positions, derived.indices);
    for (auto& nrm : derived.normals)
        nrm = glm::normalize(nrm);
    // The frames the renderer will use: the primitive's own tangents when it carries them, else MikkTSpace
    // per corner (what generateTangentsSplitting gives the renderer; equal to the per-vertex frames wherever
    // a vertex's corners agree, and right at unsplit mirror seams too).
    std::vector<glm::vec4> tangents;
    if (derived.tangents.size() == derived.positions.size()) {
        tangents.reserve(derived.indices.size());
        for (auto i : derived.indices)
            tangents.push_back(derived.tangents[i]);
    } else {
        tangents = computeTangentsPerCorner(derived.positions, derived.normals, derived.uv0, derived.indices);
    }

    auto rays = detail::MasterRays::build(master);
    if (!rays) return rays.error();
    detail::Level0 l0 = detail::bakeLevel0(master, **rays, derived, tangents, s, progress);

    // Padding; the fallback (nothing hit at all) is the material's colour on a flat, unoccluded surface.
    const glm::vec3 base = s.material.baseColor;
    const std::vector<float> fallback{
        base.r, base.g, base.b, 0, 0, 1, 0, 1, alphaSqFromGloss(s.material.glossiness)};
    BakedMaps maps;
    maps.states = detail::dilate(l0.texels, l0.covered, s.dilatePx, fallback);
    maps.report = l0.report;

    double hmin = 1e300, hmax = -1e300;
    for (size_t i = 0; i < l0.covered.size(); ++i)
        if (l0.covered[i])
            hmin = std::min(hmin, double(l0.texels.v[i * detail::kChannels + detail::kHeight])),
            hmax = std::max(hmax, double(l0.texels.v[i * detail::kChannels + detail::kHeight]));
    if (hmin > hmax) hmin = hmax = 0;
    maps.heightOffsetMm = hmin;
    maps.heightScaleMm = hmax > hmin ? hmax - hmin : 1e-3; // a flat result still decodes to its offset

    const int size = s.size;
    ImageData diffuse(size, size, 4, PixelType::U8),
        normal(size, size, 4, s.normalBits == 16 ? PixelType::U16 : PixelType::U8),
        height(size, size, 1, PixelType::U16), gloss(size, size, 1, PixelType::U8),
        occlusion(size, size, 1, PixelType::U8);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const float* t = l0.texels.at(x, y);
            for (int c = 0; c < 3; ++c)
                diffuse.set(x, y, c, float(colour::srgbEncode(std::clamp(double(t[c]), 0.0, 1.0))));
            diffuse.set(x, y, 3, 1.0f);
            glm::vec3 nrm(t[detail::kNx], t[detail::kNy], t[detail::kNz]);
            nrm = glm::length(nrm) > 1e-6f ? glm::normalize(nrm) : glm::vec3(0, 0, 1);
            for (int c = 0; c < 3; ++c)
                normal.set(x, y, c, nrm[c] * 0.5f + 0.5f);
            normal.set(x, y, 3, 1.0f);
            height.set(x, y, 0, float((t[detail::kHeight] - maps.heightOffsetMm) / maps.heightScaleMm));
            gloss.set(x, y, 0, glossFromAlphaSq(t[detail::kAlphaSq]));
            occlusion.set(x, y, 0, t[detail::kOcclusion]);
        }
    maps.diffuse = diffuseMipChain(diffuse);
    normalGlossMipChains(normal, gloss, maps.normal, maps.gloss);
    maps.height = linearMipChain(height);
    maps.occlusion = linearMipChain(occlusion);
    maps.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (progress) progress("bake", 1.0);
    return maps;
}

} // namespace vitrine::pipeline::bake
