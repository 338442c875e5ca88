// Ray-cast truth for the generated photo sets (photo_set.h): Embree 3 over the true surface (Wald et al.
// 2014), true depth and normal maps per camera, and a dense COLMAP workspace built from the true cameras.
#include "photo_set.h"

#include "vitrine/atomic_file.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <map>
#include <tbb/parallel_for.h>

namespace vitrine::test {
namespace {

class EmbreeSurface final : public TruthSurface {
public:
    ~EmbreeSurface() override {
        if (m_scene) rtcReleaseScene(m_scene);
        if (m_device) rtcReleaseDevice(m_device);
    }
    bool init(const pipeline::master::TriMesh& mesh) {
        m_device = rtcNewDevice(nullptr);
        if (!m_device) return false;
        m_scene = rtcNewScene(m_device);
        rtcSetSceneFlags(m_scene, RTC_SCENE_FLAG_ROBUST);
        RTCGeometry g = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
        auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.faces.size()));
        if (!vb || !ib) {
            rtcReleaseGeometry(g);
            return false;
        }
        // The object is centred at the origin, so float vertices lose nothing to a far-away offset.
        for (size_t i = 0; i < mesh.positions.size(); ++i)
            for (int k = 0; k < 3; ++k) vb[3 * i + size_t(k)] = float(mesh.positions[i][k]);
        for (size_t f = 0; f < mesh.faces.size(); ++f)
            for (int k = 0; k < 3; ++k) ib[3 * f + size_t(k)] = mesh.faces[f][size_t(k)];
        rtcCommitGeometry(g);
        rtcAttachGeometry(m_scene, g);
        rtcReleaseGeometry(g);
        rtcCommitScene(m_scene);
        return rtcGetDeviceError(m_device) == RTC_ERROR_NONE;
    }
    double cast(const glm::dvec3& o, const glm::dvec3& d, glm::dvec3* normal) const override {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh{};
        rh.ray.org_x = float(o.x), rh.ray.org_y = float(o.y), rh.ray.org_z = float(o.z);
        rh.ray.dir_x = float(d.x), rh.ray.dir_y = float(d.y), rh.ray.dir_z = float(d.z);
        rh.ray.tnear = 0.0f;
        rh.ray.tfar = 1e30f;
        rh.ray.mask = ~0u;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(m_scene, &ctx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return -1.0;
        if (normal) *normal = glm::normalize(glm::dvec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
        return rh.ray.tfar;
    }

private:
    RTCDevice m_device = nullptr;
    RTCScene m_scene = nullptr;
};

// The world-space unit ray through image coordinate (u, v) of COLMAP's camera model.
glm::dvec3 pixelRay(const TruthCamera& c, double u, double v) {
    return glm::normalize(glm::transpose(c.R) * glm::dvec3((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0));
}

} // namespace

std::shared_ptr<const TruthSurface> makeTruthSurface(const pipeline::master::TriMesh& mesh) {
    auto s = std::make_shared<EmbreeSurface>();
    if (!s->init(mesh)) return nullptr;
    return s;
}

int camerasSeeing(const PhotoSet& set, const glm::dvec3& X) {
    int views = 0;
    for (const TruthCamera& c : set.cameras) {
        const glm::dvec3 xc = c.R * X + c.t;
        if (xc.z <= 0) continue;
        const double u = c.fx * xc.x / xc.z + c.cx, v = c.fy * xc.y / xc.z + c.cy;
        if (u < 0 || v < 0 || u >= c.width || v >= c.height) continue;
        const glm::dvec3 C = c.centre();
        if (std::abs(set.rays->cast(C, glm::normalize(X - C), nullptr) - glm::length(X - C)) < 0.05) ++views;
    }
    return views;
}

TrueMaps trueMaps(const PhotoSet& set, const TruthCamera& c) {
    TrueMaps m;
    m.depth = {c.width, c.height, 1, std::vector<float>(size_t(c.width) * c.height, 0.0f)};
    m.normal = {c.width, c.height, 3, std::vector<float>(size_t(c.width) * c.height * 3, 0.0f)};
    const glm::dvec3 C = c.centre();
    std::vector<int> hitRows(size_t(c.height), 0);
    tbb::parallel_for(0, c.height, [&](int y) {
        for (int x = 0; x < c.width; ++x) {
            const glm::dvec3 d = pixelRay(c, x, y); // COLMAP's dense-map sampling, see workspace.h
            glm::dvec3 n;
            const double t = set.rays->cast(C, d, &n);
            if (t <= 0) continue;
            glm::dvec3 nc = c.R * n;
            if (glm::dot(nc, c.R * d) > 0) nc = -nc; // facing the camera
            m.depth.at(x, y) = float(t * (c.R * d).z);
            for (int k = 0; k < 3; ++k) m.normal.at(x, y, k) = float(nc[k]);
            ++hitRows[size_t(y)];
        }
    });
    size_t hits = 0;
    for (int h : hitRows) hits += size_t(h);
    m.coverage = double(hits) / (double(c.width) * c.height);
    return m;
}

Result<void> writeTruthWorkspace(const PhotoSet& set, const std::filesystem::path& ws, bool writeTrueMaps) {
    namespace rc = pipeline::reconstruct;
    std::error_code ec;
    for (const char* sub : {"images", "sparse", "stereo/depth_maps", "stereo/normal_maps", "stereo/consistency_graphs"})
        std::filesystem::create_directories(ws / sub, ec);
    if (ec) return makeError(ws.string() + ": cannot create the workspace: " + ec.message());
    if (set.cameras.empty()) return makeError("truth workspace: the photo set has no cameras");
    rc::SparseModel model;
    const TruthCamera& c0 = set.cameras[0];
    model.cameras.push_back({1, "PINHOLE", c0.width, c0.height, {c0.fx, c0.fy, c0.cx, c0.cy}});
    for (size_t i = 0; i < set.cameras.size(); ++i) {
        const TruthCamera& c = set.cameras[i];
        std::filesystem::copy_file(set.photos[i], ws / "images" / c.name, std::filesystem::copy_options::overwrite_existing, ec);
        if (ec) return makeError(set.photos[i].string() + ": cannot copy it into the workspace: " + ec.message());
        rc::ModelImage im;
        im.id = std::uint32_t(i + 1);
        im.cameraId = 1;
        im.name = c.name;
        im.R = c.R;
        im.q = rc::quaternionFromRotation(c.R);
        im.t = c.t;
        model.images.push_back(im);
    }
    // Sparse points: a grid of pixels of every camera cast onto the surface; a point is kept with every
    // camera that sees it unoccluded (the cast from that camera lands within 0.05 mm of it) and in frame.
    constexpr int kStep = 40;
    std::uint64_t nextId = 1;
    for (size_t i = 0; i < set.cameras.size(); ++i) {
        const TruthCamera& c = set.cameras[i];
        for (int y = kStep / 2; y < c.height; y += kStep)
            for (int x = kStep / 2; x < c.width; x += kStep) {
                const glm::dvec3 C = c.centre(), d = pixelRay(c, x + 0.5, y + 0.5);
                const double t = set.rays->cast(C, d, nullptr);
                if (t <= 0) continue;
                const glm::dvec3 X = C + t * d;
                rc::ModelPoint p;
                p.id = nextId;
                p.rgb = {128, 128, 128};
                std::vector<std::pair<size_t, glm::dvec2>> seen;
                for (size_t j = 0; j < set.cameras.size(); ++j) {
                    const TruthCamera& o = set.cameras[j];
                    const glm::dvec3 xc = o.R * X + o.t;
                    if (xc.z <= 0) continue;
                    const glm::dvec2 uv(o.fx * xc.x / xc.z + o.cx, o.fy * xc.y / xc.z + o.cy);
                    if (uv.x < 0 || uv.y < 0 || uv.x >= o.width || uv.y >= o.height) continue;
                    const glm::dvec3 Co = o.centre(), dir = glm::normalize(X - Co);
                    const double to = set.rays->cast(Co, dir, nullptr);
                    if (to <= 0 || std::abs(to - glm::length(X - Co)) > 0.05) continue;
                    seen.push_back({j, uv});
                }
                if (seen.size() < 3) continue;
                p.xyz = X;
                for (const auto& [j, uv] : seen) {
                    auto& obs = model.images[j].points2D;
                    p.track.push_back({std::uint32_t(j + 1), std::uint32_t(obs.size())});
                    obs.push_back({uv, std::int64_t(nextId)});
                }
                model.points.push_back(std::move(p));
                ++nextId;
            }
    }
    if (auto w = rc::writeTextModel(ws / "sparse", model); !w) return w;
    std::vector<std::string> names;
    std::string patchMatch;
    for (const auto& c : set.cameras) {
        names.push_back(c.name);
        patchMatch += c.name + "\n__auto__, 20\n"; // COLMAP's default: the 20 images sharing most points (src/mvs/patch_match.cc)
    }
    if (auto w = rc::writeFusionConfig(ws / "stereo" / "fusion.cfg", names); !w) return w;
    if (auto w = writeFileAtomically(ws / "stereo" / "patch-match.cfg", std::string_view(patchMatch)); !w) return w;
    if (writeTrueMaps)
        for (const auto& c : set.cameras) {
            const TrueMaps m = trueMaps(set, c);
            if (auto w = rc::writeDenseMap(rc::depthMapPath(ws, c.name), m.depth); !w) return w;
            if (auto w = rc::writeDenseMap(rc::normalMapPath(ws, c.name), m.normal); !w) return w;
        }
    return {};
}

} // namespace vitrine::test
