// Vertex colours of a scene's primitive from its material (tri_mesh.h, primitiveColours).
#include "vitrine/pipeline/master/base_colour.h"
#include "vitrine/pipeline/master/tri_mesh.h"

namespace vitrine::pipeline::master {

std::vector<glm::vec4> primitiveColours(const asset::Scene& scene, const asset::Primitive& p) {
    const size_t n = p.positions.size();
    const asset::Material* m = p.material >= 0 && size_t(p.material) < scene.materials.size() ? &scene.materials[size_t(p.material)] : nullptr;
    const std::optional<BaseColourMap> map = m ? BaseColourMap::of(scene, *m) : std::nullopt;
    const std::vector<glm::vec2>& uvs = map && map->texCoord() == 1 ? p.uv1 : p.uv0;
    const bool hasColours = p.colors.size() == n;
    const bool sampled = map && uvs.size() == n; // the asset model holds two UV sets
    if (!hasColours && !sampled) return {};
    // Without a material the vertex colours are the scan's own (PLY, OBJ and STL colours): taken as they are.
    const glm::vec4 factor = m ? baseColourFactor(*m) : glm::vec4(1.0f);
    std::vector<glm::vec4> out(n, factor);
    if (hasColours)
        for (size_t i = 0; i < n; ++i) out[i] *= p.colors[i];
    if (sampled)
        for (size_t i = 0; i < n; ++i) out[i] *= map->sample(uvs[i]);
    return out;
}

} // namespace vitrine::pipeline::master
