#version 460
// Screen-space subsurface scattering: one of the two passes of a separable blur of the subsurface
// target (mesh.frag.glsl's outDiffuse: rgb diffuse radiance of scattering materials, a the profile's
// d in pixels, 0 elsewhere), after Jimenez et al. 2015, "Separable Subsurface Scattering" (Computer
// Graphics Forum 34(6)), with the Burley normalized diffusion profile (subsurface.glsl, [CB15]).
// The 1D kernel is the profile's line-spread function, its marginal along one axis:
//   P(x) = integral R(sqrt(x^2 + y^2)) dy = (K0(|x|/d) + K0(|x|/(3d))) / (4 pi d),
// which integrates to 1 (integral K0(|x|/d) dx = pi d). The product kernel P(x) P(y) of the two passes
// is not radially symmetric, but a straight edge is blurred by it exactly as by R itself (an edge's
// spread is the integral of the line-spread function), which is what the tests measure.
// Pixel k != 0 of the kernel weighs the integral of P over [k - 1/2, k + 1/2] (3-point Gauss-Legendre);
// the centre takes the rest, 1 - sum, so that the weights always sum to 1 (no energy is made or lost)
// and the mass beyond kMaxRadius lands in the centre. Taps on pixels that do not scatter, lie outside
// the image, or whose d differs from the centre's by more than 30 % (a depth discontinuity: d is
// inversely proportional to view depth) read the centre's value instead (Jimenez 2015, "follow the
// surface"). Pixels that do not scatter (a = 0) are left alone: pass 0 writes 0, pass 1 discards.
// K0 is Abramowitz & Stegun 1964, 9.8.5-9.8.6 (polynomial approximations, |error| < 2e-7 relative).
#extension GL_GOOGLE_include_directive : require

layout(set = 0, binding = 0) uniform sampler2D src;
layout(push_constant) uniform Push { vec4 p; } pc; // xy: one-pixel step (1,0) or (0,1); z: 1 = the second pass
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 outColor;

const float PI = 3.14159265358979;
const int kMaxRadius = 64; // pixels each side

float besselI0(float x) { // A&S 9.8.1, |x| <= 3.75
    float t = x / 3.75;
    t *= t;
    return 1.0 + t * (3.5156229 + t * (3.0899424 + t * (1.2067492 + t * (0.2659732 + t * (0.0360768 + t * 0.0045813)))));
}

float besselK0(float x) {
    if (x <= 2.0) { // A&S 9.8.5
        float t = x * x / 4.0;
        return -log(x / 2.0) * besselI0(x) +
               (-0.57721566 + t * (0.42278420 + t * (0.23069756 + t * (0.03488590 + t * (0.00262698 + t * (0.00010750 + t * 0.00000740))))));
    }
    float t = 2.0 / x; // A&S 9.8.6
    return exp(-x) / sqrt(x) *
           (1.25331414 + t * (-0.07832358 + t * (0.02189568 + t * (-0.01062446 + t * (0.00587872 + t * (-0.00251540 + t * 0.00053208))))));
}

// The line-spread function in units of d: p(u) = (K0(u) + K0(u/3)) / (4 pi), u > 0.
float lineSpread(float u) { return (besselK0(u) + besselK0(u / 3.0)) / (4.0 * PI); }

// Integral of P over pixel k >= 1 for a profile of width d pixels (in u = x / d).
float pixelWeight(int k, float d) {
    float a = (float(k) - 0.5) / d, b = (float(k) + 0.5) / d;
    float m = 0.5 * (a + b), h = 0.5 * (b - a);
    const float g = 0.7745966692; // sqrt(3/5)
    return h * ((5.0 / 9.0) * lineSpread(m - g * h) + (8.0 / 9.0) * lineSpread(m) + (5.0 / 9.0) * lineSpread(m + g * h));
}

void main() {
    ivec2 size = textureSize(src, 0);
    ivec2 c = ivec2(gl_FragCoord.xy);
    vec4 centre = texelFetch(src, c, 0);
    float d = centre.a;
    if (d <= 0.0) {
        if (pc.p.z > 0.5) discard;
        outColor = vec4(0.0);
        return;
    }
    ivec2 step = ivec2(pc.p.xy);
    int radius = min(int(ceil(16.0 * d)), kMaxRadius); // beyond 16 d the profile holds < 0.3 % of its mass
    vec3 sum = vec3(0.0);
    float side = 0.0; // the weights of the taps k != 0
    for (int k = 1; k <= radius; ++k) {
        float w = pixelWeight(k, d);
        if (w < 1e-7) break;
        for (int s = -1; s <= 1; s += 2) {
            ivec2 q = c + s * k * step;
            vec3 v = centre.rgb;
            if (all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, size))) {
                vec4 t = texelFetch(src, q, 0);
                if (t.a > 0.0 && abs(t.a - d) <= 0.3 * d) v = t.rgb;
            }
            sum += w * v;
        }
        side += 2.0 * w;
    }
    sum += max(1.0 - side, 0.0) * centre.rgb;
    outColor = vec4(sum / max(side, 1.0), pc.p.z > 0.5 ? 0.0 : d);
}
