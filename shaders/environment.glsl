// Environment lighting: uniform colour or an equirectangular map.
//  [1] Ramamoorthi & Hanrahan 2001, "An Efficient Representation for Irradiance Environment Maps", Eq. 12
//      (the 9 SH coefficients, already convolved with the clamped cosine and divided by pi on the CPU).
//  [2] Karis 2013, "Real Shading in Unreal Engine 4" (split sum: prefiltered radiance x DFG(NoV, r)).
// The specular radiance of a map is read from its GGX-prefiltered cube map (renderer/environment.h,
// prefilterGgxCube): level k holds the radiance convolved with the lobe of roughness k / (levels - 1).
// The background reads the lat-long map itself.
#ifndef ENVIRONMENT_GLSL
#define ENVIRONMENT_GLSL

vec3 rotateY(vec3 d, float angle) {
    float c = cos(angle), s = sin(angle);
    return vec3(c * d.x + s * d.z, d.y, -s * d.x + c * d.z);
}

// Equirectangular lookup: u = 0.5 + atan(x, -z) / 2pi (image centre looks along -Z), v = acos(y) / pi.
vec2 equirectUv(vec3 d) {
    return vec2(0.5 + atan(d.x, -d.z) / (2.0 * PI), acos(clamp(d.y, -1.0, 1.0)) / PI);
}

vec3 shIrradiance(vec4 sh[9], vec3 n) {
    // Real SH basis constants (Ramamoorthi & Hanrahan 2001, Eq. 3).
    vec3 r = sh[0].rgb * 0.282095;
    r += sh[1].rgb * (0.488603 * n.y) + sh[2].rgb * (0.488603 * n.z) + sh[3].rgb * (0.488603 * n.x);
    r += sh[4].rgb * (1.092548 * n.x * n.y) + sh[5].rgb * (1.092548 * n.y * n.z);
    r += sh[6].rgb * (0.315392 * (3.0 * n.z * n.z - 1.0));
    r += sh[7].rgb * (1.092548 * n.x * n.z) + sh[8].rgb * (0.546274 * (n.x * n.x - n.y * n.y));
    return max(r, vec3(0.0));
}
#endif
