// The capture's lighting, estimated from the projected colours and divided out (docs/texture.md,
// "Shading"). A turntable studio is an ambient field (the room, a light tent) and one key lamp, so the
// irradiance model is
//   E(p) = ambient * AO(p) + key * max(0, n(p) . l) * S(p, l)
// with AO the cosine-weighted ambient occlusion and S the key light's cast shadow, both ray cast against
// the master. The key's direction starts from the first-order spherical-harmonic fit of the luminance
// against the normal (Ramamoorthi & Hanrahan 2001, "An efficient representation for irradiance
// environment maps": the first two bands carry most of a diffuse surface's irradiance), then is refined
// over a cone of directions with the shadows cast; (ambient, key) >= 0 by least squares for each. The
// albedo's variation is what the fit leaves as residual: it averages out over many vertices because it
// does not depend on the normal.
#include "texture_internal.h"
#include "vitrine/low_discrepancy.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vitrine::pipeline::texture::detail {
namespace {

// Unit directions in a cone of half-angle `cone` around `axis`, Fibonacci-spaced, the axis first.
std::vector<glm::dvec3> coneDirections(const glm::dvec3& axis, double cone, int n) {
    const glm::dvec3 a = glm::normalize(axis);
    const glm::dvec3 t = glm::normalize(glm::cross(std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0), a)), b = glm::cross(a, t);
    std::vector<glm::dvec3> out{a};
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 1; i < n; ++i) {
        const double z = 1.0 - (1.0 - std::cos(cone)) * double(i) / double(n - 1), r = std::sqrt(std::max(0.0, 1.0 - z * z));
        out.push_back(glm::normalize(a * z + t * (r * std::cos(golden * i)) + b * (r * std::sin(golden * i))));
    }
    return out;
}

} // namespace

LightingEstimate estimateLighting(const master::TriMesh& mesh, const std::vector<glm::vec3>& radiance, const std::vector<std::uint8_t>& valid,
                                  const bake::MasterRays& rays, const ProjectSettings& s, std::vector<float>& irradiance) {
    const size_t nv = mesh.positions.size();
    irradiance.assign(nv, 1.0f);
    LightingEstimate est;
    std::vector<glm::dvec3> n(nv, glm::dvec3(0.0));
    for (const auto& F : mesh.faces) {
        const glm::dvec3 fn = glm::cross(mesh.positions[F[1]] - mesh.positions[F[0]], mesh.positions[F[2]] - mesh.positions[F[0]]);
        for (auto v : F) n[v] += fn; // area-weighted
    }
    for (auto& x : n) x = glm::length(x) > 0 ? glm::normalize(x) : glm::dvec3(0, 1, 0);
    const double diag = master::bounds(mesh).diagonal();
    const double lift = 1e-4 * diag;
    // Ambient occlusion of every vertex (Malley's method, PBRT 3 §13.6.3; a Hammersley set rotated per vertex).
    std::vector<float> ao(nv, 1.0f);
    const int nr = std::max(0, s.occlusionRays);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, 512), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t v = r.begin(); v < r.end(); ++v) {
            if (nr == 0) break;
            const glm::dvec3 a = n[v];
            const glm::dvec3 t = glm::normalize(glm::cross(std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0), a)), b = glm::cross(a, t);
            const float rot = float((v * 2654435761u) % 65536u) / 65536.0f;
            int open = 0;
            for (int k = 0; k < nr; ++k) {
                float u1 = (float(k) + 0.5f) / float(nr), u2 = radicalInverse2(std::uint32_t(k)) + rot;
                u2 -= std::floor(u2);
                const double rad = std::sqrt(u1), phi = 2 * std::numbers::pi * u2;
                const glm::dvec3 d = t * (rad * std::cos(phi)) + b * (rad * std::sin(phi)) + a * std::sqrt(std::max(0.0, 1.0 - u1));
                open += !rays.occluded(mesh.positions[v] + a * lift, glm::vec3(d), float(diag));
            }
            ao[v] = float(open) / float(nr);
        }
    });
    // The fit is made on the differences of log luminance along the master's edges (Land & McCann 1971,
    // "Lightness and retinex theory"): log y = log albedo + log E, and an artefact's albedo is mostly
    // piecewise constant, so inside a patch the difference is the irradiance's alone, and the few edges
    // that cross a patch boundary are outliers, which an L1 cost ignores. A fit of log y itself would be
    // dominated by the albedo's contrast: measured on the test scene, 16 degrees off against 2.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (const auto& F : mesh.faces)
        for (int k = 0; k < 3; ++k) {
            const auto a = F[size_t(k)], b = F[size_t(k + 1) % 3];
            if (a < b && valid[a] && valid[b]) edges.emplace_back(a, b);
        }
    const size_t stride = std::max<size_t>(1, edges.size() / std::max<size_t>(1, s.fitVertices));
    std::vector<std::pair<std::uint32_t, std::uint32_t>> fitEdges;
    for (size_t i = 0; i < edges.size(); i += stride) fitEdges.push_back(edges[i]);
    if (fitEdges.size() < 16) return est;
    std::vector<std::uint32_t> fit; // the vertices of the fitted edges
    std::vector<std::uint8_t> inFit(nv, 0);
    for (const auto& [a, b] : fitEdges)
        for (auto v : {a, b})
            if (!inFit[v]) inFit[v] = 1, fit.push_back(v);
    std::vector<double> logY(nv, 0.0), cosl(nv, 0.0);
    for (auto v : fit) logY[v] = std::log(std::max(1e-4, double(luminance(radiance[v]))));
    // How much of the ambient light the object's own occlusion blocks, g in [0, 1]: all of it in a room
    // (g = 1), none of it under a renderer's unshadowed environment light (g = 0); fitted too.
    auto cost = [&](double k, double g) { // mean |d log y - d log E|, E = (1 - k) (1 - g + g AO) + k cos S
        double sum = 0;
        auto logE = [&](std::uint32_t v) { return std::log(std::max(1e-3, (1.0 - k) * (1.0 - g + g * ao[v]) + k * cosl[v])); };
        for (const auto& [a, b] : fitEdges) sum += std::abs(logY[a] - logY[b] - logE(a) + logE(b));
        return sum / double(fitEdges.size());
    };
    auto shade = [&](const glm::dvec3& l) { // cos S for every fitted vertex
        tbb::parallel_for(tbb::blocked_range<size_t>(0, fit.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t i = r.begin(); i < r.end(); ++i) {
                const auto v = fit[i];
                const double c = glm::dot(n[v], l);
                cosl[v] = c > 0 && !rays.occluded(mesh.positions[v] + n[v] * lift, glm::vec3(l), float(diag)) ? c : 0.0;
            }
        });
    };
    double bestVar = cost(0.0, 1.0), bestK = 0.0, bestG = 1.0;
    for (double g : {0.0, 0.25, 0.5, 0.75})
        if (const double v = cost(0.0, g); v < bestVar) bestVar = v, bestG = g;
    const double ambientOnlyVar = bestVar;
    glm::dvec3 bestDir(0, 1, 0);
    auto search = [&](const std::vector<glm::dvec3>& dirs, double k0, double k1, int steps) {
        for (const glm::dvec3& l : dirs) {
            shade(l);
            for (int j = 0; j <= steps; ++j) {
                const double k = k0 + (k1 - k0) * double(j) / double(steps);
                if (k <= 0 || k > 1) continue;
                for (double g : {0.0, 0.25, 0.5, 0.75, 1.0})
                    if (const double v = cost(k, g); v < bestVar) bestVar = v, bestK = k, bestG = g, bestDir = l;
            }
        }
    };
    // Coarse: the whole sphere (a cone of 180 degrees) and key shares 0.1 ... 1; then a cone around the best.
    search(coneDirections(glm::dvec3(0, 1, 0), std::numbers::pi, std::max(8, 4 * s.keyDirections)), 0.0, 1.0, 10);
    if (bestK > 0) {
        const double k = bestK;
        search(coneDirections(bestDir, s.keyConeDeg * std::numbers::pi / 180.0 / 4.0, std::max(1, s.keyDirections)), std::max(0.0, k - 0.1), std::min(1.0, k + 0.1), 8);
        // The key's share and the occlusion share with the direction fixed, on the log luminance itself:
        // the edge differences place the key light well (its shadows' boundaries), but weigh its strength
        // weakly, since most edges lie inside a lit or a shadowed region; the variance of log y - log E over
        // the vertices weighs the lit against the shadowed side as a whole.
        shade(bestDir);
        auto variance = [&](double kk, double g) {
            double sum = 0, sum2 = 0;
            for (auto v : fit) {
                const double r = logY[v] - std::log(std::max(1e-3, (1.0 - kk) * (1.0 - g + g * ao[v]) + kk * cosl[v]));
                sum += r, sum2 += r * r;
            }
            const double m = sum / double(fit.size());
            return sum2 / double(fit.size()) - m * m;
        };
        // (Measured on the test scene: the key's share 0.48 this way, 0.44 by the edges' L1 cost, true 0.55.)
        double bestV = variance(bestK, bestG);
        for (int j = 1; j <= 50; ++j)
            for (double g : {0.0, 0.25, 0.5, 0.75, 1.0})
                if (const double v = variance(0.02 * j, g); v < bestV) bestV = v, bestK = 0.02 * j, bestG = g;
        bestVar = cost(bestK, bestG);
    }
    est.estimated = true;
    est.keyDirection = bestDir;
    est.key = bestK, est.ambient = 1.0 - bestK, est.occlusionShare = bestG;
    est.residual = bestVar;
    est.residualWithoutKey = ambientOnlyVar;
    est.vertices = fit.size();
    size_t shadowed = 0;
    std::vector<std::uint8_t> lit(nv, 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nv, 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t v = r.begin(); v < r.end(); ++v) {
            const double cosl = glm::dot(n[v], bestDir);
            const bool reached = est.key > 0 && cosl > 0 && !rays.occluded(mesh.positions[v] + n[v] * lift, glm::vec3(bestDir), float(diag));
            lit[v] = reached;
            irradiance[v] = std::max(float(s.minIrradiance), float(est.ambient * (1.0 - bestG + bestG * ao[v]) + (reached ? est.key * cosl : 0.0)));
        }
    });
    for (auto v : fit) shadowed += !lit[v];
    est.shadowedFraction = double(shadowed) / double(fit.size());
    return est;
}

} // namespace vitrine::pipeline::texture::detail
