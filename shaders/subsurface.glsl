// Which materials scatter under the surface, and how wide their diffusion profile is on screen.
// References:
//  [CB15] Christensen & Burley 2015, "Approximate Reflectance Profiles for Efficient Subsurface
//         Scattering" (Pixar technical memo 15-04): the normalized diffusion profile
//         R(r) = A (e^{-r/d} + e^{-r/(3d)}) / (8 pi d r), with d = l / s(A) and, for l the diffuse mean
//         free path, the fit s(A) = 1.9 - A + 3.5 (A - 0.8)^2.
//  [J01]  Jensen et al. 2001, "A Practical Model for Subsurface Light Transport", Table 2 (marble:
//         sigma_s' = 2.19/2.62/3.00 mm^-1, sigma_a = 0.0021/0.0041/0.0071 mm^-1, so the diffuse mean free
//         path 1/sqrt(3 sigma_a sigma_t') is 8.5/5.6/4.0 mm).
// A material scatters when it has KHR_materials_diffuse_transmission (factor > 0) or KHR_materials_volume
// (thickness > 0) and is not alpha-blended. Its diffuse mean free path l (mm) is the volume's
// attenuationDistance when given, else kDefaultDiffuseMfpMm (marble's green channel, [J01]). One l for
// all three channels (the profile is not spectral here). A = the luminance of the diffuse albedo.
#ifndef SUBSURFACE_GLSL
#define SUBSURFACE_GLSL

const float kDefaultDiffuseMfpMm = 5.6;

bool subsurfaceMaterial(MaterialUniforms m) {
    return (m.transmission.x > 0.0 || m.transmission.y > 0.0) && m.flags.y != 2.0;
}

// The profile's d in pixels at world position p (m): d (mm) * pixels per mm at p's view depth.
// pixelsPerMetre: FrameUniforms::subsurface.y; perspective cameras divide by the view depth (m).
// Never below 1e-4 so that the subsurface target's alpha marks every scattering pixel (sss.frag.glsl).
float subsurfaceWidthPx(MaterialUniforms m, vec3 diffuseAlbedo, vec3 p, vec4 cameraPosition, vec3 cameraForward,
                        float pixelsPerMetre) {
    float A = clamp(dot(diffuseAlbedo, vec3(0.2126, 0.7152, 0.0722)), 0.0, 1.0);
    float l = m.transmission.z > 0.0 ? m.transmission.z : kDefaultDiffuseMfpMm;
    float d = l / (1.9 - A + 3.5 * (A - 0.8) * (A - 0.8)); // mm [CB15]
    float depth = cameraPosition.w > 0.5 ? 1.0 : max(dot(p - cameraPosition.xyz, cameraForward), 1e-4);
    return max(d * 0.001 * pixelsPerMetre / depth, 1e-4);
}
#endif
