#pragma once
// CPU side of environment lighting: the uniform colour or the equirectangular map, its 9 SH irradiance
// coefficients (Ramamoorthi & Hanrahan 2001), and the split-sum DFG table (Karis 2013).
#include "vitrine/image.h"
#include "vitrine/renderer/render_settings.h"
#include "vitrine/result.h"

#include <array>

namespace vitrine::render {

struct EnvironmentData {
    int mode = 0;                   // gpu::kEnvNone / kEnvUniform / kEnvMap
    glm::vec3 uniformRadiance{0.0f};
    ImageData map;                  // RGBA F32, equirectangular (mode == kEnvMap)
    std::vector<std::array<ImageData, 6>> cube; // prefilterGgxCube(map): [level][face], what the shader reads
    std::array<glm::vec3, 9> sh{};  // irradiance / pi (so that diffuse radiance = albedo * sum)
    float intensity = 1.0f;
    float rotation = 0.0f;          // radians about +Y
};

// `useDefault`: what EnvironmentSpec::Kind::Default resolves to (the dim studio ambient, or none).
// Errors: unreadable map, a map that is not 2:1, NaN/negative radiance.
Result<EnvironmentData> loadEnvironment(const EnvironmentSpec& spec, bool useDefault);

// GGX-prefiltered radiance in a cube map (Karis 2013 split sum, with N = V = R): level k of the returned
// chain (level 0 is faceSize x faceSize, each level half the one before, down to 8x8: coarser faces would
// show the cube's six faces on the roughest surfaces) holds, for each of
// the six faces in Vulkan order (+X, -X, +Y, -Y, +Z, -Z; Vulkan 1.3 §16.5.4 "Cube Map Face Selection"),
// the map convolved with the GGX lobe of perceptual roughness k / (levels - 1), so that the shader's
// textureLod at roughness * (levels - 1) reads the prefiltered radiance. Level 0 is the map resampled
// from its box-filtered pyramid; the others use filtered importance sampling (Křivánek & Colbert 2008):
// each of 64 Hammersley samples reads the pyramid level matched to its pdf. RGBA F32.
// Precondition: `equirect` is RGBA F32, 2:1; faceSize a power of two.
std::vector<std::array<ImageData, 6>> prefilterGgxCube(const ImageData& equirect, int faceSize);
// The face size used for a map: a power of two near width / 4, from 128 (five roughness levels) to 256.
int cubeFaceSize(const ImageData& equirect);
// The unit direction through (s, t) in [0,1]^2 of cube face `face` (Vulkan 1.3 §16.5.4, inverted).
glm::vec3 cubeDirection(int face, float s, float t);

// The built-in neutral studio (EnvironmentSpec::Kind::Studio), 256 x 128, exactly achromatic (R = G = B):
// grey walls (radiance 0.35 at the horizon, darker above), a floor of 0.12, a large soft key box above
// front-left (radiance 6), a rim strip behind right (3) and a fill panel on the right (1.2).
ImageData studioEnvironment();

// Projects an equirectangular radiance map onto 9 SH coefficients of irradiance/pi.
std::array<glm::vec3, 9> irradianceSh(const ImageData& equirect);

// The split-sum DFG table: the scale A and bias B with  integral(f_spec cos) = F0 * A + F90 * B  for GGX
// with height-correlated Smith visibility, at NoV = i/(size-1) and perceptual roughness = j/(size-1), so
// that the end points 0 and 1 are table entries (shaders read it at (x (size-1) + 0.5) / size).
// Returned as size*size pairs, NoV along x, roughness along y.
std::vector<glm::vec2> dfgTable(int size, int samples);

} // namespace vitrine::render
