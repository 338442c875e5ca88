#pragma once
// A material's base-colour texture, ready to be sampled in linear light on the CPU: the one sampler behind
// the master's vertex colours (tri_mesh.h, primitiveColours) and the baker's diffuse from a textured scan
// (bake/scan_texture.h), so that both read a scan's texture exactly alike.
//
// What it follows:
//   - the texture is sRGB-encoded (glTF 2.0 §3.9.2, baseColorTexture; an OBJ's map_Kd is taken the same
//     way, as every photogrammetry exporter writes it), decoded per texel with the exact piecewise curve of
//     IEC 61966-2-1 (vitrine/colour.h) before the interpolation, never after; float images (EXR, HDR) are
//     linear already;
//   - uv in glTF convention, (0,0) the top-left of the image (glTF 2.0 §3.8.2; the importer turns an OBJ's
//     vt, whose v runs up, into this: importer/obj_reader.cpp), after KHR_texture_transform;
//   - bilinear filtering (the samplers' LINEAR magnification) with the sampler's wrap modes applied to each
//     of the four texel indices, as a GPU does (glTF 2.0 §3.8.4.3, "Wrapping": wrapS/wrapT are the GL wrap
//     modes; OpenGL 4.6 §8.14.2 applies them to the texel coordinates i0, i1, j0, j1), so that a Repeat
//     texture blends its left and right columns at the border and a ClampToEdge one does not.
// The map keeps a pointer to the scene's image: the scene must outlive it.
#include "vitrine/asset.h"
#include "vitrine/image.h"

#include <optional>

namespace vitrine::pipeline::master {

class BaseColourMap {
  public:
    // The base colour texture of `material` (the diffuse texture in the specular-glossiness workflow);
    // nullopt when it has none or the texture names no image of the scene (or an empty one).
    static std::optional<BaseColourMap> of(const asset::Scene& scene, const asset::Material& material);

    // Linear RGBA of the texture at `uv` (the primitive's coordinates, before the texture transform);
    // the material's factor is not applied.
    glm::vec4 sample(glm::vec2 uv) const;

    int texCoord() const { return m_texCoord; } // which UV set of the primitive (0: uv0, 1: uv1)
    const ImageData& image() const { return *m_image; }

  private:
    const ImageData* m_image = nullptr;
    asset::Sampler m_sampler;
    glm::mat3 m_transform{1.0f};
    int m_texCoord = 0;
    glm::vec4 texel(int x, int y) const;
};

// Whether some primitive of the scene with triangles has a base colour texture it can sample: an image,
// and UVs of the texture's set for every vertex.
bool hasSampledBaseColourTexture(const asset::Scene& scene);

// The base colour factor of a material (diffuseFactor in the specular-glossiness workflow), linear RGBA.
glm::vec4 baseColourFactor(const asset::Material& material);

} // namespace vitrine::pipeline::master
