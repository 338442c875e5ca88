// The projection from the photos onto the master (projective.h has the steps; docs/texture.md the
// reasoning): builds the per-photo depth maps, the face candidates, the view selection, the levelling and
// the seam strips, then answers the baker's queries point by point.
#include "texture_internal.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace vitrine::pipeline::texture {
namespace {

using namespace detail;
using Clock = std::chrono::steady_clock;

class Projection final : public ProjectedColour {
  public:
    std::vector<glm::dvec3> positions;
    std::vector<std::array<std::uint32_t, 3>> faces;
    std::vector<PhotoView> views;
    std::vector<ViewMaps> maps;
    std::vector<glm::vec3> viewGain;
    std::vector<std::int32_t> label;
    std::vector<std::array<std::int32_t, 8>> best; // per face, its best candidates (view ids, -1 padded)
    VertexLabels L;
    Feather F;
    ProjectSettings settings;
    ProjectReport rep;

    const ProjectReport& report() const override { return rep; }
    const std::vector<std::int32_t>& faceLabels() const override { return label; }

    // The photo's colour at p, levelled by `logGain`, or nothing where it does not see p.
    std::optional<glm::vec3> colourIn(std::int32_t l, const glm::dvec3& p, const glm::vec3& logGain) const {
        const PhotoView& v = views[size_t(l)];
        glm::dvec2 px;
        double z;
        if (!project(v, p, px, z) || !inside(v, px, 0.5) || !visible(v, maps[size_t(l)], px, z)) return std::nullopt;
        return sample(v, px) * glm::exp(logGain - viewGain[size_t(l)]);
    }

    std::vector<float> irradiance; // per vertex, relative; empty: no shading removed

    float irradianceAt(std::uint32_t face, float u, float v) const override {
        if (irradiance.empty() || face >= faces.size()) return 1.0f;
        const auto& T = faces[face];
        return (1.0f - u - v) * irradiance[T[0]] + u * irradiance[T[1]] + v * irradiance[T[2]];
    }

    std::optional<glm::vec3> at(std::uint32_t face, float u, float v, const glm::dvec3& p) const override {
        auto c = radianceAt(face, u, v, p);
        if (c && !irradiance.empty()) *c /= irradianceAt(face, u, v);
        return c;
    }

    std::optional<glm::vec3> radianceAt(std::uint32_t face, float u, float v, const glm::dvec3& p) const override {
        if (face >= faces.size()) return std::nullopt;
        const std::int32_t own = label[face];
        if (own < 0) return std::nullopt;
        const auto& T = faces[face];
        const float w[3] = {1.0f - u - v, u, v};
        // The labels in play: the face's own and every region whose strip reaches one of its corners.
        std::int32_t ls[16];
        int nl = 0;
        ls[nl++] = own;
        for (int k = 0; k < 3; ++k)
            for (auto i = F.offset[T[size_t(k)]]; i < F.offset[T[size_t(k)] + 1] && nl < 16; ++i)
                if (std::find(ls, ls + nl, F.entries[i].label) == ls + nl) ls[nl++] = F.entries[i].label;
        glm::vec3 acc(0.0f);
        float wsum = 0;
        for (int li = 0; li < nl; ++li) {
            const std::int32_t l = ls[li];
            float sd = 0;
            glm::vec3 g(0.0f);
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t vk = T[size_t(k)];
                float sk = F.w;
                glm::vec3 gk(0.0f);
                bool found = false;
                for (auto i = F.offset[vk]; i < F.offset[vk + 1]; ++i)
                    if (F.entries[i].label == l) sk = F.entries[i].s, gk = F.entries[i].gain, found = true;
                if (!found)
                    if (const int j = L.find(vk, l); j >= 0) sk = -F.w, gk = L.gain[size_t(j)];
                sd += w[k] * sk, g += w[k] * gk;
            }
            float omega = std::clamp(0.5f - sd / (2.0f * F.w), 0.0f, 1.0f);
            if (l == own) omega = std::max(omega, 1e-3f);
            if (omega <= 0) continue;
            if (const auto c = colourIn(l, p, g)) acc += omega * *c, wsum += omega;
        }
        // The robust check: the median of the best photos that see p. A blend far from it (a highlight, a
        // shadow or an occluder in the chosen photo) gives way to the photos that agree with the median.
        glm::vec3 cs[8];
        int nc = 0;
        for (int i = 0; i < settings.robustViews && i < 8 && best[face][size_t(i)] >= 0; ++i)
            if (const auto c = colourIn(best[face][size_t(i)], p, glm::vec3(0.0f))) cs[nc++] = *c;
        if (wsum <= 0) { // the chosen photo does not see this point after all (an occlusion inside the face)
            if (nc == 0) return std::nullopt;
            acc = cs[0], wsum = 1;
        }
        glm::vec3 out = acc / wsum;
        if (nc >= 3) {
            glm::vec3 med;
            for (int c = 0; c < 3; ++c) {
                float ch[8];
                for (int i = 0; i < nc; ++i) ch[i] = cs[i][c];
                std::sort(ch, ch + nc);
                med[c] = nc % 2 ? ch[nc / 2] : 0.5f * (ch[nc / 2 - 1] + ch[nc / 2]);
            }
            auto far = [&](const glm::vec3& x) {
                const glm::vec3 d = glm::abs(logColour(x) - logColour(med));
                return std::max({d.r, d.g, d.b}) > float(settings.outlierLog);
            };
            if (far(out)) {
                glm::vec3 sum(0.0f);
                int n = 0;
                for (int i = 0; i < nc; ++i)
                    if (!far(cs[i])) sum += cs[i], ++n;
                out = n > 0 ? sum / float(n) : med;
            }
        }
        return glm::max(out, glm::vec3(0.0f));
    }

    std::vector<glm::vec4> vertexColours(const std::vector<glm::vec4>& fallback) const override {
        std::vector<glm::vec4> out(positions.size(), glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
        if (fallback.size() == positions.size()) out = fallback;
        std::vector<std::uint8_t> done(positions.size(), 0);
        for (size_t f = 0; f < faces.size(); ++f) {
            if (label[f] < 0) continue;
            for (int k = 0; k < 3; ++k) {
                const auto v = faces[f][size_t(k)];
                if (done[v]) continue;
                const float u = k == 1 ? 1.0f : 0.0f, w = k == 2 ? 1.0f : 0.0f;
                if (const auto c = at(std::uint32_t(f), u, w, positions[v])) out[v] = glm::vec4(*c, 1.0f), done[v] = 1;
            }
        }
        return out;
    }
};

} // namespace

Result<std::shared_ptr<const ProjectedColour>> projectPhotos(const master::TriMesh& master, std::vector<PhotoView> views,
                                                             const ProjectSettings& s, const ProgressFn& progress) {
    const auto t0 = Clock::now();
    if (master.faces.empty()) return makeError("texture: the master has no faces");
    for (const auto& f : master.faces)
        for (auto v : f)
            if (v >= master.positions.size()) return makeError("texture: the master has a face with a vertex index out of range");
    for (const auto& p : master.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return makeError("texture: the master has a non-finite vertex");
    if (s.depthDownscale < 1 || s.depthDownscale > 16 || s.maxCandidates < 1 || s.bpIterations < 0 || !(s.smoothness >= 0) ||
        !(s.outlierLog > 0) || !(s.featherMm >= 0) || s.robustViews < 0 || s.robustViews > 8 || !(s.levelSmoothness >= 0) ||
        s.occlusionRays < 0 || s.occlusionRays > 1024 || !(s.keyConeDeg >= 0 && s.keyConeDeg <= 180) || s.keyDirections < 1 ||
        s.keyDirections > 4096 || !(s.minIrradiance > 0 && s.minIrradiance <= 1))
        return makeError("texture: a projection setting is out of range");
    std::erase_if(views, [&](const PhotoView& v) { return std::find(s.exclude.begin(), s.exclude.end(), v.name) != s.exclude.end(); });
    if (views.empty()) return makeError("texture: no photos to project (all held out, or none given)");
    for (const auto& v : views) {
        if (v.width < 2 || v.height < 2 || v.srgb.size() != size_t(v.width) * size_t(v.height) * 3)
            return makeError("texture: " + v.name + ": the image's size does not match its camera (" + std::to_string(v.width) + "x" +
                             std::to_string(v.height) + ")");
        if (!(v.fx > 0) || !(v.fy > 0) || !std::isfinite(v.fx) || !std::isfinite(v.fy) || !std::isfinite(v.cx) || !std::isfinite(v.cy))
            return makeError("texture: " + v.name + ": the camera's focal length or principal point is not valid");
    }
    auto rays = bake::MasterRays::build(master);
    if (!rays) return makeError("texture: " + rays.message());

    auto P = std::make_shared<Projection>();
    P->settings = s;
    P->positions = master.positions;
    P->faces = master.faces;
    std::vector<glm::dvec3> normals(master.faces.size());
    for (size_t f = 0; f < master.faces.size(); ++f) {
        const auto& F = master.faces[f];
        const glm::dvec3 n = glm::cross(master.positions[F[1]] - master.positions[F[0]], master.positions[F[2]] - master.positions[F[0]]);
        const double len = glm::length(n);
        normals[f] = len > 0 ? n / len : glm::dvec3(0.0);
    }
    FaceCandidates cands(master.faces.size());
    P->maps.resize(views.size());
    for (size_t i = 0; i < views.size(); ++i) {
        P->maps[i] = buildViewMaps(views[i], **rays, s.depthDownscale);
        const auto sharp = sharpnessImage(views[i]);
        addViewCandidates(master, normals, views[i], std::int32_t(i), P->maps[i], sharp, s, cands);
        if (progress) progress("texture: visibility", double(i + 1) / double(views.size()));
    }
    const auto t1 = Clock::now();
    P->viewGain = filterCandidates(cands, views.size(), s, &P->rep.rejected);
    size_t seen = 0;
    for (const auto& c : cands) seen += !c.empty();
    if (seen == 0)
        return makeError("texture: none of the " + std::to_string(views.size()) +
                         " photos sees the model: the cameras do not look at it (check that the photos and cameras belong to this scan, "
                         "in the same frame)");
    const FaceGraph graph = buildFaceGraph(master);
    P->label = selectViews(cands, graph, s);
    P->best.assign(master.faces.size(), {-1, -1, -1, -1, -1, -1, -1, -1});
    for (size_t f = 0; f < cands.size(); ++f)
        for (size_t i = 0; i < cands[f].size() && i < 8; ++i) P->best[f][i] = cands[f][i].view;
    cands = {};
    if (progress) progress("texture: view selection", 1.0);
    const auto t2 = Clock::now();
    P->views = std::move(views);
    P->L = vertexLabels(master, P->label);
    const LevellingStats lev = levelColours(master, P->views, P->maps, P->viewGain, s, P->L);
    double edgeSum = 0;
    for (const auto& F : master.faces)
        for (int k = 0; k < 3; ++k) edgeSum += glm::length(master.positions[F[size_t(k)]] - master.positions[F[size_t(k + 1) % 3]]);
    const double meanEdge = edgeSum / (3.0 * double(master.faces.size()));
    const double w = s.featherMm > 0 ? s.featherMm : std::max(3.0 * meanEdge, 0.005 * master::bounds(master).diagonal());
    P->F = buildFeather(master, P->L, float(w));
    if (progress) progress("texture: levelling", 1.0);
    const auto t3 = Clock::now();
    if (s.removeShading) {
        // The vertices' colours before any division, for the fit.
        std::vector<glm::vec3> radiance(master.positions.size(), glm::vec3(0.0f));
        std::vector<std::uint8_t> valid(master.positions.size(), 0);
        for (size_t f = 0; f < master.faces.size(); ++f) {
            if (P->label[f] < 0) continue;
            for (int k = 0; k < 3; ++k) {
                const auto v = master.faces[f][size_t(k)];
                if (valid[v]) continue;
                if (const auto c = P->radianceAt(std::uint32_t(f), k == 1 ? 1.0f : 0.0f, k == 2 ? 1.0f : 0.0f, master.positions[v]))
                    radiance[v] = *c, valid[v] = 1;
            }
        }
        P->rep.lighting = estimateLighting(master, radiance, valid, **rays, s, P->irradiance);
        if (!P->rep.lighting.estimated) P->irradiance.clear();
        if (progress) progress("texture: shading", 1.0);
    }
    const auto t4 = Clock::now();

    ProjectReport& r = P->rep;
    r.views = P->views.size();
    r.faces = master.faces.size();
    r.facesSeen = seen;
    std::vector<std::uint8_t> used(P->views.size(), 0);
    for (auto l : P->label)
        if (l >= 0) used[size_t(l)] = 1;
    for (auto u : used) r.labelsUsed += u;
    for (size_t f = 0; f < graph.neighbours.size(); ++f)
        for (auto g : graph.neighbours[f])
            if (g > std::int32_t(f) && P->label[f] != P->label[size_t(g)]) ++r.seamEdges;
    r.seamLogBefore = lev.before, r.seamLogAfter = lev.after;
    r.secondsVisibility = std::chrono::duration<double>(t1 - t0).count();
    r.secondsSelection = std::chrono::duration<double>(t2 - t1).count();
    r.secondsLevelling = std::chrono::duration<double>(t3 - t2).count();
    r.secondsShading = std::chrono::duration<double>(t4 - t3).count();
    r.secondsTotal = std::chrono::duration<double>(t4 - t0).count();
    return std::shared_ptr<const ProjectedColour>(std::move(P));
}

} // namespace vitrine::pipeline::texture
