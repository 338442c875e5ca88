#pragma once
// Procedural test scenes (built in code, no files): spheres, planes, and a ColorChecker-like flat patch.
#include "vitrine/asset.h"

namespace vitrine::test {

// UV sphere of `radius` mm centred at `centre`, with normals, UVs and tangents-ready data.
asset::Primitive uvSphere(float radius, glm::vec3 centre, int rings = 48, int segments = 96);
// Axis-aligned quad in the XY plane facing +Z, side `size` mm, centred at `centre`.
asset::Primitive quad(float size, glm::vec3 centre);

// Adds a primitive with its own material as a root node; returns the material index.
int addObject(asset::Scene& scene, asset::Primitive prim, const asset::Material& material);

// A material with KHR_materials_specular specularFactor 0: a pure Lambertian (Burley at normal incidence).
asset::Material lambertian(glm::vec3 albedo);
asset::Material pbr(glm::vec3 baseColor, float metallic, float roughness);

// Orthographic camera looking down -Z from z = +1000 mm, half-height `ymag` mm, attached to a node.
void addOrthoCamera(asset::Scene& scene, float ymag);

} // namespace vitrine::test
