// Ray queries against the master with Embree 3 (Wald et al. 2014, "Embree: a kernel framework for efficient
// CPU ray tracing"). Vertices are stored relative to the bounding-box centre so that float precision is
// spent on the object, not on its distance from the origin. The scene is built ROBUST (watertight
// traversal): a ray through a shared edge does not slip between its two triangles.
#include "vitrine/pipeline/bake/master_rays.h"

#include <embree3/rtcore.h>

#include <limits>
#include <string>

namespace vitrine::pipeline::bake {
namespace {

class EmbreeRays final : public MasterRays {
  public:
    ~EmbreeRays() override {
        if (m_scene) rtcReleaseScene(m_scene);
        if (m_device) rtcReleaseDevice(m_device);
    }

    Result<void> init(const master::TriMesh& mesh) {
        m_device = rtcNewDevice(nullptr);
        if (!m_device)
            return makeError("bake: Embree device creation failed (error " +
                             std::to_string(int(rtcGetDeviceError(nullptr))) + ")");
        m_scene = rtcNewScene(m_device);
        rtcSetSceneFlags(m_scene, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(m_scene, RTC_BUILD_QUALITY_HIGH);
        const master::Box box = master::bounds(mesh);
        m_centre = 0.5 * (box.min + box.max);
        RTCGeometry geom = rtcNewGeometry(m_device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
        auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.faces.size()));
        if (!vb || !ib) {
            rtcReleaseGeometry(geom);
            return makeError("bake: Embree could not allocate the master's buffers (" +
                             std::to_string(mesh.faces.size()) + " triangles)");
        }
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            const glm::dvec3 p = mesh.positions[i] - m_centre;
            vb[3 * i] = float(p.x), vb[3 * i + 1] = float(p.y), vb[3 * i + 2] = float(p.z);
        }
        for (size_t f = 0; f < mesh.faces.size(); ++f)
            for (int k = 0; k < 3; ++k)
                ib[3 * f + k] = mesh.faces[f][k];
        rtcCommitGeometry(geom);
        rtcAttachGeometry(m_scene, geom);
        rtcReleaseGeometry(geom);
        rtcCommitScene(m_scene);
        if (const RTCError e = rtcGetDeviceError(m_device); e != RTC_ERROR_NONE)
            return makeError("bake: Embree scene build failed (error " + std::to_string(int(e)) + ")");
        return {};
    }

    RayHit intersect(const glm::dvec3& origin, const glm::vec3& dir, float tmax) const override {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh{};
        setRay(rh.ray, origin, dir, tmax);
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(m_scene, &ctx, &rh);
        RayHit out;
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
        out.hit = true;
        out.t = rh.ray.tfar;
        out.prim = rh.hit.primID;
        out.u = rh.hit.u;
        out.v = rh.hit.v;
        return out;
    }

    bool occluded(const glm::dvec3& origin, const glm::vec3& dir, float tmax) const override {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay ray{};
        setRay(ray, origin, dir, tmax);
        rtcOccluded1(m_scene, &ctx, &ray);
        return ray.tfar == -std::numeric_limits<float>::infinity();
    }

  private:
    void setRay(RTCRay& ray, const glm::dvec3& origin, const glm::vec3& dir, float tmax) const {
        const glm::dvec3 o = origin - m_centre;
        ray.org_x = float(o.x), ray.org_y = float(o.y), ray.org_z = float(o.z);
        ray.dir_x = dir.x, ray.dir_y = dir.y, ray.dir_z = dir.z;
        ray.tnear = 0.0f;
        ray.tfar = tmax;
        ray.mask = 0xFFFFFFFFu;
        ray.flags = 0;
        ray.time = 0.0f;
    }

    RTCDevice m_device = nullptr;
    RTCScene m_scene = nullptr;
    glm::dvec3 m_centre{0.0};
};

} // namespace

Result<std::unique_ptr<MasterRays>> MasterRays::build(const master::TriMesh& mesh) {
    auto rays = std::make_unique<EmbreeRays>();
    if (auto r = rays->init(mesh); !r) return r.error();
    return std::unique_ptr<MasterRays>(std::move(rays));
}

} // namespace vitrine::pipeline::bake
