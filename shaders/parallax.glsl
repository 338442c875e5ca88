// Parallax occlusion mapping (POM) of a height map, with self-shadowing.
//  [1] Tatarchuk 2006, "Dynamic Parallax Occlusion Mapping with Approximate Soft Shadows", I3D '06:
//      §3 the view ray is marched through the height field in linear steps (more at grazing angles) and
//      the hit refined by intersecting the segment between the last two samples with the height
//      profile; §4 the same march towards the light gives a soft self-shadow from the largest height
//      of the field above the light ray, weighted down with distance along it.
//  [2] Schüler 2006, "Normal Mapping without Precomputed Tangents", ShaderX5 §2.6: the surface's
//      derivatives dp/du, dp/dv from the screen-space derivatives of position and uv.
// Units: heights are millimetres (docs/architecture.md: a signed displacement along the low-poly normal,
// height = offset + scale * R), so the uv shift per mm of height follows from dp/du, dp/dv in mm; no
// artist-tuned "parallax scale". The reference (rendered) surface is height 0.
// UV atlases (a derived model's chart atlas, pipeline/uv): a ray marched far across the map leaves its
// chart and reads other charts' texels, which showed as speckles near silhouettes. Two limits keep it
// inside (both vanish for ordinary views, so the tests' head-on and 40-45 degree views are unchanged):
//  - parallaxFade: the relief is scaled down smoothly from full at V.N >= kParallaxFadeFull (66 deg
//    from the normal) to flat at V.N <= kParallaxFadeZero (81 deg), where the shift per mm grows as
//    1 / V.N;
//  - parallaxUv: the largest uv offset along the view ray is at most kParallaxMaxTexels texels of the
//    height map's finest mip level in use (the pixel's smaller level-0 footprint, as the anisotropic
//    filter reads it, at least 1 texel; the larger axis would allow long rays where uvs converge, at
//    poles); a longer ray is flattened (its shift scaled) to that length. With the baker's 4-texel padding and 8-texel
//    dilation (pipeline/uv, pipeline/bake) this is about the band of filled texels around a chart.
#ifndef PARALLAX_GLSL
#define PARALLAX_GLSL

struct UvFrame {
    vec3 dpdu;   // mm per unit u
    vec3 dpdv;   // mm per unit v
    vec3 N;      // unit normal of the (dpdu, dpdv) plane, on the side of the interpolated normal
    vec2 gradX;  // d(uv)/dx, d(uv)/dy of the undisplaced uv (textureGrad inside loops)
    vec2 gradY;
    bool valid;  // false where the uv mapping is degenerate on this pixel quad
};

// [2]: dp/dx = dp/du du/dx + dp/dv dv/dx and likewise for y; inverting the 2x2 uv Jacobian gives
// dp/du, dp/dv. Call in uniform control flow (derivatives).
UvFrame uvFrame(vec3 pMm, vec2 uv, vec3 interpolatedNormal) {
    UvFrame f;
    vec3 dpx = dFdx(pMm), dpy = dFdy(pMm);
    f.gradX = dFdx(uv);
    f.gradY = dFdy(uv);
    float det = f.gradX.x * f.gradY.y - f.gradX.y * f.gradY.x;
    f.valid = abs(det) > 1e-24;
    float inv = f.valid ? 1.0 / det : 0.0;
    f.dpdu = (f.gradY.y * dpx - f.gradX.y * dpy) * inv;
    f.dpdv = (-f.gradY.x * dpx + f.gradX.x * dpy) * inv;
    vec3 n = cross(f.dpdu, f.dpdv);
    // Guard: a nearly singular uv Jacobian (edge-on triangles) can overflow dp/du x dp/dv to inf, whose
    // normalisation would be NaN; such pixels get no parallax.
    f.valid = f.valid && dot(n, n) > 1e-30 && !any(isinf(n)) && !isinf(dot(n, n));
    n = f.valid ? normalize(n) : interpolatedNormal;
    f.N = dot(n, interpolatedNormal) < 0.0 ? -n : n;
    return f;
}

// The uv change per mm travelled along the tangential part of the unit direction W: solves
// W - N (W.N) = a dp/du + b dp/dv (normal equations of the 2x2 Gram matrix).
vec2 uvPerMm(UvFrame f, vec3 W) {
    float uu = dot(f.dpdu, f.dpdu), uv = dot(f.dpdu, f.dpdv), vv = dot(f.dpdv, f.dpdv);
    vec2 rhs = vec2(dot(W, f.dpdu), dot(W, f.dpdv));
    float det = uu * vv - uv * uv;
    vec2 r = det > 0.0 ? vec2(vv * rhs.x - uv * rhs.y, uu * rhs.y - uv * rhs.x) / det : vec2(0.0);
    // Guard: an overflowing Gram matrix (nearly singular frames) would give inf / inf = NaN; no shift.
    return any(isnan(r)) || any(isinf(r)) ? vec2(0.0) : r;
}

float heightMm(sampler2D map, vec2 uv, UvFrame f, vec2 scaleOffset) {
    return scaleOffset.y + scaleOffset.x * textureGrad(map, uv, f.gradX, f.gradY).r;
}

const float kParallaxFadeFull = 0.4;  // V.N
const float kParallaxFadeZero = 0.15;
const float kParallaxMaxTexels = 8.0;

// The (scale, offset) of the height map after the grazing fade (see the header). V: towards the eye.
vec2 parallaxFade(vec2 scaleOffset, UvFrame f, vec3 V) {
    return scaleOffset * smoothstep(kParallaxFadeZero, kParallaxFadeFull, dot(V, f.N));
}

// [1] §3. V: unit direction from the surface towards the eye. Returns the uv where the view ray meets
// the height field; hitHeight receives the height there (mm).
vec2 parallaxUv(sampler2D map, vec2 uv, UvFrame f, vec3 V, vec2 scaleOffset, out float hitHeight) {
    float hLo = min(scaleOffset.y, scaleOffset.y + scaleOffset.x);
    float hHi = max(scaleOffset.y, scaleOffset.y + scaleOffset.x);
    // Below ~6 degrees of elevation the shift grows without bound; the clamp keeps it finite ([1] §3
    // limits the offset the same way).
    float VoN = max(dot(V, f.N), 0.1);
    vec2 shift = uvPerMm(f, V) / VoN; // the ray at height h (mm) above the surface is at uv + h * shift
    // The offset bound (header): |h * shift| in level-0 texels <= kParallaxMaxTexels * footprint.
    vec2 size = vec2(textureSize(map, 0));
    float footprint = max(1.0, min(length(f.gradX * size), length(f.gradY * size)));
    float reach = max(abs(hLo), abs(hHi)) * length(shift * size);
    if (reach > kParallaxMaxTexels * footprint) shift *= kParallaxMaxTexels * footprint / reach;
    int steps = int(mix(48.0, 12.0, VoN)); // [1]: sample count rises towards grazing views
    float dh = (hHi - hLo) / float(steps);
    float h = hHi;
    float prevAbove = h - heightMm(map, uv + h * shift, f, scaleOffset); // > 0: the ray is above the field
    hitHeight = h;
    if (prevAbove <= 0.0) return uv + h * shift;
    for (int i = 1; i <= steps; ++i) {
        float hn = hHi - dh * float(i);
        float above = hn - heightMm(map, uv + hn * shift, f, scaleOffset);
        if (above <= 0.0 || i == steps) {
            // Secant between the last sample above the field and the first below it.
            float t = above <= 0.0 ? prevAbove / max(prevAbove - above, 1e-12) : 1.0;
            hitHeight = h - t * dh;
            return uv + hitHeight * shift;
        }
        prevAbove = above;
        h = hn;
    }
    return uv + hitHeight * shift;
}

// [1] §4: visibility (0..1) of the light in unit direction L from the hit point (uv, height hit).
// The largest height of the field above the light ray, weighted by (1 - i/n) so that distant blockers
// give softer, lighter shadows, over a quarter of the height range, is the occluded fraction.
float parallaxShadow(sampler2D map, vec2 uv, float hit, UvFrame f, vec3 L, vec2 scaleOffset) {
    float LoN = dot(L, f.N);
    if (LoN <= 0.0) return 1.0; // the lit side decides; the BSDF is zero here anyway
    float hHi = max(scaleOffset.y, scaleOffset.y + scaleOffset.x);
    float range = abs(scaleOffset.x);
    if (hHi - hit <= 1e-4 * range) return 1.0;
    vec2 shift = uvPerMm(f, L) / max(LoN, 0.05);
    const int kSteps = 24;
    float occluded = 0.0;
    for (int i = 1; i <= kSteps; ++i) {
        float h = hit + (hHi - hit) * float(i) / float(kSteps);
        float above = heightMm(map, uv + (h - hit) * shift, f, scaleOffset) - h;
        occluded = max(occluded, above * (1.0 - float(i) / float(kSteps)));
    }
    return 1.0 - clamp(occluded / (0.25 * range), 0.0, 1.0);
}
#endif
