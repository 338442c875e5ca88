// Level-0 texel values: for each supersample centre on a derived UV triangle, a ray pair along ±normal
// finds the nearest master surface within Δmax (docs/bake.md, "Rays"); the hit gives the signed height,
// the master's smooth normal in the derived tangent frame, its interpolated vertex colour and its ambient
// occlusion. The supersamples of a texel are box-averaged (colour in linear light, normals averaged; the
// length of their mean feeds Toksvig's variance, docs/bake.md, "Gloss").
#include "bake_internal.h"
#include "vitrine/pipeline/bake/mips.h"
#include "vitrine/low_discrepancy.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <numbers>

namespace vitrine::pipeline::bake::detail {
namespace {

// The master's shading normal per triangle corner (index 3 * face + k): smooth, but split where faces meet
// at more than the crease angle — the same normals the master's glb is shaded with (master::toPrimitive),
// so a crease the master keeps sharp is baked sharp, not rounded into the normal map.
std::vector<glm::dvec3> masterCornerNormals(const master::TriMesh& m, double creaseAngleDeg) {
    const asset::Primitive p = master::toPrimitive(m, creaseAngleDeg);
    std::vector<glm::dvec3> n(p.indices.size());
    for (size_t i = 0; i < p.indices.size(); ++i) n[i] = glm::dvec3(p.normals[p.indices[i]]);
    return n;
}

float hashToUnit(std::uint32_t x) { // a per-texel Cranley-Patterson rotation (integer hash, "lowbias32")
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return float(x >> 8) * (1.0f / 16777216.0f);
}

struct Sample {
    bool hit = false;
    double height = 0;
    glm::vec3 nTangent{0, 0, 1};
    glm::vec3 colour{0};
    int aoRays = 0, aoBlocked = 0; // this supersample's share of the texel's occlusion rays
};

} // namespace

Level0 bakeLevel0(const master::TriMesh& master, const MasterRays& rays, const asset::Primitive& d,
                  const std::vector<glm::vec4>& tangents, const BakeSettings& s, const ProgressFn& progress) {
    const int size = s.size, ss = s.supersample, res = size * ss;
    const double diag = master::bounds(master).diagonal();
    const float dmax = float(s.maxDistanceRel * diag);
    const float aoDist = float(s.occlusionDistanceRel * diag);
    const double ambiguity = s.ambiguityRel * dmax;
    std::size_t overlaps = 0;
    const std::vector<TexelHit> raster = rasterise(d.uv0, d.indices, res, &overlaps);
    const std::vector<glm::dvec3> mn = masterCornerNormals(master, s.creaseAngleDeg);
    const bool colours = master.hasColors();
    const float alphaSq0 = alphaSqFromGloss(s.material.glossiness);

    Level0 out;
    out.texels = FloatImage(size, size, kChannels);
    out.covered.assign(size_t(size) * size, 0);
    std::atomic<size_t> samples{0}, misses{0}, ambiguous{0}, backFacing{0}, rowsDone{0}, inTriangle{0};
    std::atomic<double> maxAbsHeight{0};

    // seed: per supersample (its Cranley-Patterson rotation of the occlusion directions).
    const int aoPerSample = s.occlusionRays > 0 ? (s.occlusionRays + ss * ss - 1) / (ss * ss) : 0;
    auto sampleAt = [&](const TexelHit& th, std::uint32_t seed, Sample& smp, size_t& amb, size_t& back) {
        const std::uint32_t* tri = &d.indices[size_t(th.tri) * 3];
        const float w[3] = {1.0f - th.b1 - th.b2, th.b1, th.b2};
        glm::dvec3 p(0.0);
        glm::vec3 n(0.0f), tv(0.0f);
        float handed = 0;
        for (int k = 0; k < 3; ++k) {
            p += double(w[k]) * glm::dvec3(d.positions[tri[k]]);
            n += w[k] * d.normals[tri[k]];
            tv += w[k] * glm::vec3(tangents[size_t(th.tri) * 3 + size_t(k)]);
            handed += w[k] * tangents[size_t(th.tri) * 3 + size_t(k)].w;
        }
        n = glm::normalize(n);
        // The frame the shader builds (shaders/mesh.frag.glsl, shadingNormal): T Gram-Schmidt against N,
        // B = cross(N, T) * w.
        glm::vec3 t = tv - n * glm::dot(n, tv);
        t = glm::dot(t, t) > 1e-20f ? glm::normalize(t)
                                    : glm::normalize(glm::cross(
                                          std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0), n));
        const glm::vec3 b = glm::cross(n, t) * (handed < 0 ? -1.0f : 1.0f);

        const RayHit up = rays.intersect(p, n, dmax), down = rays.intersect(p, -n, dmax);
        if (!up.hit && !down.hit) return;
        const bool useUp = up.hit && (!down.hit || up.t <= down.t);
        const RayHit& h = useUp ? up : down;
        const glm::vec3 hdir = useUp ? n : -n;
        // Ambiguous (docs/bake.md, "Rays"): (a) front and back hits at near-equal distances, two distinct
        // points; (b) a thin shell: just beyond the chosen hit, within the same small distance, a second
        // surface facing the other way (the ray enters and leaves a sheet thinner than the tolerance).
        bool isAmbiguous = up.hit && down.hit &&
                           std::abs(double(up.t) - down.t)<ambiguity&& double(up.t) + down.t> ambiguity;
        if (!isAmbiguous && ambiguity > 0) {
            const float skip = float(1e-4 * dmax);
            const RayHit next =
                rays.intersect(p + glm::dvec3(hdir) * double(h.t + skip), hdir, float(ambiguity));
            if (next.hit) {
                auto facing = [&](std::uint32_t prim) {
                    const auto& g = master.faces[prim];
                    const glm::dvec3 ng = glm::cross(master.positions[g[1]] - master.positions[g[0]],
                                                     master.positions[g[2]] - master.positions[g[0]]);
                    return glm::dot(ng, glm::dvec3(hdir)) > 0;
                };
                isAmbiguous = facing(h.prim) != facing(next.prim);
            }
        }
        if (isAmbiguous) ++amb;
        smp.hit = true;
        smp.height = useUp ? h.t : -double(h.t);
        const auto& f = master.faces[h.prim];
        const double wm[3] = {1.0 - h.u - h.v, h.u, h.v};
        glm::dvec3 q(0.0), nm(0.0);
        glm::dvec4 col(0.0);
        for (int k = 0; k < 3; ++k) {
            q += wm[k] * master.positions[f[k]];
            nm += wm[k] * mn[3 * size_t(h.prim) + size_t(k)];
            if (colours) col += wm[k] * glm::dvec4(master.colors[f[k]]);
        }
        nm = glm::normalize(nm);
        if (glm::dot(glm::vec3(nm), n) < 0) ++back;
        smp.nTangent =
            glm::vec3(glm::dot(glm::vec3(nm), t), glm::dot(glm::vec3(nm), b), glm::dot(glm::vec3(nm), n));
        smp.colour = colours ? glm::vec3(col) : s.material.baseColor;
        if (s.colour)
            if (const auto c = s.colour->at(h.prim, h.u, h.v, q)) smp.colour = *c;

        // Ambient occlusion (cosine-weighted hemisphere about the master's shading normal; Pharr et al. PBRT
        // 3 §13.6.3 Malley's method), distance-limited to aoDist. A texel's occlusionRays are shared out
        // among its supersamples: each casts ceil(occlusionRays / ss^2) from its own hit, a Hammersley set
        // (PBRT 3 §7.4.1) with its own Cranley-Patterson rotation, so every supersample's estimate is
        // unbiased on its own. The origin is lifted off the face along its geometric normal, oriented like
        // the shading normal; directions below the face count as occluded.
        if (s.occlusionRays > 0) {
            glm::dvec3 ng = glm::normalize(glm::cross(master.positions[f[1]] - master.positions[f[0]],
                                                      master.positions[f[2]] - master.positions[f[0]]));
            if (glm::dot(ng, nm) < 0) ng = -ng;
            const glm::vec3 nmf(nm);
            const glm::vec3 ta = glm::normalize(
                glm::cross(std::abs(nmf.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0), nmf));
            const glm::vec3 tb = glm::cross(nmf, ta);
            const glm::dvec3 origin = q + ng * (1e-5 * diag);
            const float r1 = hashToUnit(seed), r2 = hashToUnit(seed ^ 0x9e3779b9u);
            for (int k = 0; k < aoPerSample; ++k) {
                float u1 = (float(k) + 0.5f) / float(aoPerSample) + r1,
                      u2 = radicalInverse2(std::uint32_t(k)) + r2;
                u1 -= std::floor(u1), u2 -= std::floor(u2);
                const float rad = std::sqrt(u1), phi = 2.0f * std::numbers::pi_v<float> * u2;
                const glm::vec3 dir = glm::normalize(ta * (rad * std::cos(phi)) + tb * (rad * std::sin(phi)) +
                                                     nmf * std::sqrt(std::max(0.0f, 1.0f - u1)));
                ++smp.aoRays;
                if (glm::dot(glm::dvec3(dir), ng) <= 0 || rays.occluded(origin, dir, aoDist)) ++smp.aoBlocked;
            }
        }
    };

    tbb::parallel_for(tbb::blocked_range<int>(0, size), [&](const tbb::blocked_range<int>& rows) {
        size_t nSamples = 0, nMiss = 0, nAmb = 0, nBack = 0, nIn = 0;
        double localMax = 0;
        for (int y = rows.begin(); y < rows.end(); ++y) {
            for (int x = 0; x < size; ++x) {
                double acc[kChannels] = {};
                int hits = 0, aoRays = 0, aoBlocked = 0;
                for (int sy = 0; sy < ss; ++sy) {
                    for (int sx = 0; sx < ss; ++sx) {
                        const int X = x * ss + sx, Y = y * ss + sy;
                        const TexelHit& th = raster[size_t(Y) * res + X];
                        if (th.tri < 0) continue;
                        ++nIn;
                        Sample smp;
                        sampleAt(th, std::uint32_t(Y) * std::uint32_t(res) + std::uint32_t(X), smp, nAmb,
                                 nBack);
                        ++nSamples;
                        if (!smp.hit) {
                            ++nMiss;
                            continue;
                        }
                        ++hits;
                        localMax = std::max(localMax, std::abs(smp.height));
                        acc[kR] += smp.colour.r, acc[kG] += smp.colour.g, acc[kB] += smp.colour.b;
                        acc[kNx] += smp.nTangent.x, acc[kNy] += smp.nTangent.y, acc[kNz] += smp.nTangent.z;
                        acc[kHeight] += smp.height;
                        aoRays += smp.aoRays, aoBlocked += smp.aoBlocked;
                    }
                }
                if (hits == 0) continue;
                float* texel = out.texels.at(x, y);
                for (int c = 0; c < kAlphaSq; ++c)
                    texel[c] = float(acc[c] / hits);
                texel[kOcclusion] = aoRays > 0 ? 1.0f - float(aoBlocked) / float(aoRays) : 1.0f;
                const glm::vec3 mean(texel[kNx], texel[kNy], texel[kNz]);
                const float len = glm::length(mean);
                const glm::vec3 unit = len > 0 ? mean / len : glm::vec3(0, 0, 1);
                texel[kNx] = unit.x, texel[kNy] = unit.y, texel[kNz] = unit.z;
                texel[kAlphaSq] = toksvigAlphaSq(alphaSq0, len);
                out.covered[size_t(y) * size + x] = 1;
            }
        }
        samples += nSamples, misses += nMiss, ambiguous += nAmb, backFacing += nBack, inTriangle += nIn;
        double prev = maxAbsHeight.load();
        while (localMax > prev && !maxAbsHeight.compare_exchange_weak(prev, localMax)) {
        }
        const size_t done = rowsDone += size_t(rows.size());
        if (progress) progress("bake", double(done) / size);
    });

    size_t covered = 0;
    for (auto c : out.covered)
        covered += c;
    out.report.size = size;
    out.report.supersample = ss;
    out.report.samples = samples;
    out.report.misses = misses;
    out.report.ambiguous = ambiguous;
    out.report.uvOverlaps = overlaps;
    out.report.backFacing = backFacing;
    out.report.maxDistanceMm = dmax;
    out.report.maxAbsHeightMm = maxAbsHeight;
    out.report.coveredFraction = double(covered) / (double(size) * size);
    return out;
}

} // namespace vitrine::pipeline::bake::detail
