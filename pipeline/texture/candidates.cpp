// Which photos see each master face, how well, and in what colour (docs/texture.md, "Candidates").
// Quality follows the terms of Waechter et al. 2014 §4: the face's projected footprint (resolution,
// which already falls with the viewing angle), an extra cos(angle) so that grazing views lose against
// frontal ones of the same footprint, a ramp away from depth discontinuities, and relative sharpness
// (the mean gradient magnitude over the face against that of the other photos of the same face).
// The photo-consistency check replaces their mean-shift by a median: per face, the median colour of all
// photos that see it, after each photo's overall gain; a photo far from it saw a highlight, a shadow
// that moved, or an occluder that is not in the master.
#include "texture_internal.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace vitrine::pipeline::texture::detail {
namespace {

float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}

float median(std::vector<float>& v) {
    const size_t m = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(m), v.end());
    float x = v[m];
    if (v.size() % 2 == 0) x = 0.5f * (x + *std::max_element(v.begin(), v.begin() + std::ptrdiff_t(m)));
    return x;
}

// Per channel, the median weighted by each photo's quality: the consensus leans on the sharp, frontal
// photos, so that several grazing or distant ones, which agree with one another on a blurred colour, do
// not outvote the one photo that resolves the face.
glm::vec3 medianColour(const std::vector<glm::vec3>& cs, const std::vector<Candidate>& cands) {
    glm::vec3 out;
    std::vector<std::pair<float, float>> ch(cs.size());
    for (int c = 0; c < 3; ++c) {
        float total = 0;
        for (size_t i = 0; i < cs.size(); ++i) ch[i] = {cs[i][c], cands[i].quality}, total += cands[i].quality;
        std::sort(ch.begin(), ch.end());
        float acc = 0;
        out[c] = ch.back().first;
        for (const auto& [v, w] : ch)
            if ((acc += w) >= 0.5f * total) {
                out[c] = v;
                break;
            }
    }
    return out;
}

} // namespace

void addViewCandidates(const master::TriMesh& mesh, const std::vector<glm::dvec3>& faceNormals, const PhotoView& view,
                       std::int32_t vi, const ViewMaps& maps, const std::vector<float>& sharpness, const ProjectSettings& s,
                       FaceCandidates& out) {
    const glm::dvec3 C = view.centre();
    const float ramp = float(std::max(1e-3, s.discontinuityPx));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, mesh.faces.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t f = r.begin(); f < r.end(); ++f) {
            const auto& F = mesh.faces[f];
            const glm::dvec3 a = mesh.positions[F[0]], b = mesh.positions[F[1]], c = mesh.positions[F[2]];
            const glm::dvec3 centroid = (a + b + c) / 3.0;
            const glm::dvec3 toCam = C - centroid;
            const double dist = glm::length(toCam);
            const double cosAngle = glm::dot(faceNormals[f], toCam) / std::max(dist, 1e-12);
            if (!(cosAngle > 0.1)) continue; // beyond 84 degrees, or back-facing
            // The centroid and three points halfway between it and each corner.
            const glm::dvec3 pts[4] = {centroid, (4.0 * a + b + c) / 6.0, (a + 4.0 * b + c) / 6.0, (a + b + 4.0 * c) / 6.0};
            glm::vec3 colour(0.0f);
            float sharp = 0;
            int seen = 0;
            bool centroidSeen = false;
            double edge = 0;
            for (int k = 0; k < 4; ++k) {
                glm::dvec2 px;
                double z;
                if (!project(view, pts[k], px, z) || !inside(view, px, 1.0) || !visible(view, maps, px, z)) continue;
                ++seen;
                if (k == 0) centroidSeen = true, edge = edgeDistancePx(maps, px);
                colour += sample(view, px);
                const int ix = std::clamp(int(px.x), 0, view.width - 1), iy = std::clamp(int(px.y), 0, view.height - 1);
                sharp += sharpness[size_t(iy) * size_t(view.width) + size_t(ix)];
            }
            if (!centroidSeen || seen < 3) continue;
            glm::dvec2 pa, pb, pc;
            double za, zb, zc;
            if (!project(view, a, pa, za) || !project(view, b, pb, zb) || !project(view, c, pc, zc)) continue;
            const double area = 0.5 * std::abs((pb.x - pa.x) * (pc.y - pa.y) - (pc.x - pa.x) * (pb.y - pa.y));
            Candidate cand;
            cand.view = vi;
            cand.colour = colour / float(seen);
            cand.sharp = sharp / float(seen);
            cand.quality = float(area * cosAngle) * (0.05f + 0.95f * smoothstep(0.0f, ramp, float(edge)));
            out[f].push_back(cand);
        }
    });
}

std::vector<glm::vec3> filterCandidates(FaceCandidates& faces, size_t views, const ProjectSettings& s, size_t* rejected) {
    // 1. Each photo's overall gain: the median, over the faces it sees with at least two others, of its
    // log colour minus the face's (weighted) median log colour.
    std::vector<std::vector<float>> diffs(views * 3);
    std::vector<glm::vec3> logs;
    for (const auto& cands : faces) {
        if (cands.size() < 3) continue;
        logs.clear();
        for (const auto& c : cands) logs.push_back(logColour(c.colour));
        const glm::vec3 med = medianColour(logs, cands);
        for (size_t i = 0; i < cands.size(); ++i)
            for (int ch = 0; ch < 3; ++ch) diffs[size_t(cands[i].view) * 3 + size_t(ch)].push_back(logs[i][ch] - med[ch]);
    }
    std::vector<glm::vec3> gain(views, glm::vec3(0.0f));
    glm::vec3 mean(0.0f);
    size_t counted = 0;
    for (size_t v = 0; v < views; ++v) {
        for (int ch = 0; ch < 3; ++ch)
            if (auto& d = diffs[v * 3 + size_t(ch)]; !d.empty()) gain[v][ch] = median(d);
        if (!diffs[v * 3].empty()) mean += gain[v], ++counted;
    }
    // The levelled colours keep the photos' mean exposure (their geometric mean), not that of the median
    // photo of each face.
    if (counted > 0)
        for (size_t v = 0; v < views; ++v)
            if (!diffs[v * 3].empty()) gain[v] -= mean / float(counted);

    // 2. Rejection against the gain-compensated median, relative sharpness, best first.
    size_t nRejected = 0;
    const float limit = float(s.outlierLog);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, faces.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<glm::vec3> ls;
        std::vector<float> sh;
        size_t local = 0;
        for (size_t f = r.begin(); f < r.end(); ++f) {
            auto& cands = faces[f];
            if (cands.empty()) continue;
            ls.clear(), sh.clear();
            for (const auto& c : cands) ls.push_back(logColour(c.colour) - gain[size_t(c.view)]), sh.push_back(c.sharp);
            if (cands.size() >= 3) {
                const glm::vec3 med = medianColour(ls, cands);
                std::vector<Candidate> kept;
                for (size_t i = 0; i < cands.size(); ++i) {
                    const glm::vec3 d = glm::abs(ls[i] - med);
                    if (std::max({d.r, d.g, d.b}) <= limit) kept.push_back(cands[i]);
                }
                if (!kept.empty()) local += cands.size() - kept.size(), cands.swap(kept);
            }
            sh.clear();
            for (const auto& c : cands) sh.push_back(c.sharp);
            const float medSharp = std::max(median(sh), 1e-6f);
            for (auto& c : cands) c.quality *= std::clamp(c.sharp / medSharp, 0.25f, 4.0f);
            std::sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) { return x.quality > y.quality; });
            if (cands.size() > size_t(std::max(1, s.maxCandidates))) cands.resize(size_t(std::max(1, s.maxCandidates)));
        }
        std::atomic_ref<size_t>(nRejected) += local;
    });
    if (rejected) *rejected = nRejected;
    return gain;
}

} // namespace vitrine::pipeline::texture::detail
