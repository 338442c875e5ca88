#pragma once
// Ray queries against a triangle mesh in mm (the master), with Embree 3: the baker's rays along the derived
// normals, and the texturing's visibility tests from the master towards each photo's camera
// (pipeline/texture). Implemented in pipeline/bake/rays.cpp, the only file that includes Embree.
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/result.h"

#include <cstdint>
#include <memory>

namespace vitrine::pipeline::bake {

struct RayHit {
    bool hit = false;
    float t = 0;            // mm along the unit direction
    std::uint32_t prim = 0; // the mesh's face
    float u = 0, v = 0;     // barycentrics of the face's second and third vertex
};

// Thread-safe once built.
class MasterRays {
  public:
    static Result<std::unique_ptr<MasterRays>> build(const master::TriMesh& mesh);
    virtual ~MasterRays() = default;
    // Nearest hit in (0, tmax] along dir (unit), origin in mm.
    virtual RayHit intersect(const glm::dvec3& origin, const glm::vec3& dir, float tmax) const = 0;
    virtual bool occluded(const glm::dvec3& origin, const glm::vec3& dir, float tmax) const = 0;
};

} // namespace vitrine::pipeline::bake
