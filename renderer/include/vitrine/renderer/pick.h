#pragma once
// CPU picking for the viewer's double tap: the nearest surface point along a viewing ray, against
// every triangle of the scene's mesh instances (world space, mm). Brute force with a bounding-box
// reject: a 1M-triangle master takes some 10 ms per pick, which is fine for a tap.
// Ray-triangle test: Möller & Trumbore 1997, "Fast, minimum storage ray/triangle intersection";
// both faces count (scans are often open).
#include "vitrine/asset.h"

#include <glm/glm.hpp>

#include <optional>
#include <vector>

namespace vitrine::render {

class ScenePicker {
public:
    explicit ScenePicker(const asset::Scene& scene);
    // originMm: ray origin; direction: need not be unit. nullopt: no hit, or a degenerate direction.
    std::optional<glm::vec3> pick(const glm::vec3& originMm, const glm::vec3& direction) const;
    size_t triangleCount() const { return m_vertices.size() / 3; }

private:
    std::vector<glm::vec3> m_vertices; // 3 per triangle, world mm
    asset::Bounds m_bounds;
};

} // namespace vitrine::render
