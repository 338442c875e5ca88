#include "vitrine/renderer/environment.h"
#include "vitrine/low_discrepancy.h"

#include "../shaders/shared_types.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vitrine::render {
namespace {
constexpr float kPi = std::numbers::pi_v<float>;

// Real SH basis, l <= 2 (Ramamoorthi & Hanrahan 2001, Eq. 3); order matches environment.glsl.
std::array<float, 9> shBasis(const glm::vec3& n) {
    return {0.282095f,
            0.488603f * n.y,
            0.488603f * n.z,
            0.488603f * n.x,
            1.092548f * n.x * n.y,
            1.092548f * n.y * n.z,
            0.315392f * (3.0f * n.z * n.z - 1.0f),
            1.092548f * n.x * n.z,
            0.546274f * (n.x * n.x - n.y * n.y)};
}

} // namespace

namespace {

// Bilinear lookup of an RGBA F32 lat-long image by direction (environment.glsl's equirectUv; the
// longitude wraps, the latitude clamps).
glm::vec3 sampleLatLong(const ImageData& img, const glm::vec3& d) {
    const float u = 0.5f + std::atan2(d.x, -d.z) / (2.0f * kPi);
    const float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / kPi;
    const float x = u * img.width - 0.5f, y = std::clamp(v * img.height - 0.5f, 0.0f, float(img.height - 1));
    const int x0 = int(std::floor(x)), y0 = int(y), y1 = std::min(y0 + 1, img.height - 1);
    const float fx = x - float(x0), fy = y - float(y0);
    auto at = [&](int xi, int yi) {
        xi = ((xi % img.width) + img.width) % img.width;
        const float* p = reinterpret_cast<const float*>(img.bytes.data()) + (size_t(yi) * img.width + xi) * 4;
        return glm::vec3(p[0], p[1], p[2]);
    };
    return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), fx), glm::mix(at(x0, y1), at(x0 + 1, y1), fx), fy);
}

ImageData halve(const ImageData& src) {
    ImageData dst(std::max(1, src.width / 2), std::max(1, src.height / 2), 4, PixelType::F32);
    const float* s = reinterpret_cast<const float*>(src.bytes.data());
    float* d = reinterpret_cast<float*>(dst.bytes.data());
    for (int y = 0; y < dst.height; ++y)
        for (int x = 0; x < dst.width; ++x)
            for (int c = 0; c < 4; ++c) {
                float sum = 0;
                int n = 0;
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        const int sx = std::min(2 * x + dx, src.width - 1), sy = std::min(2 * y + dy, src.height - 1);
                        sum += s[(size_t(sy) * src.width + sx) * 4 + c], ++n;
                    }
                d[(size_t(y) * dst.width + x) * 4 + c] = sum / float(n);
            }
    return dst;
}

} // namespace

namespace {

// Filtered importance sampling of the GGX lobe around N = V = R (Karis 2013; Křivánek & Colbert 2008):
// 64 Hammersley samples, each read from the pyramid level whose texels match its solid angle.
glm::vec3 ggxRadiance(const std::vector<ImageData>& pyramid, const glm::vec3& N, float a2, float texelSolidAngle0) {
    constexpr int kSamples = 64;
    const int levels = int(pyramid.size());
    const glm::vec3 up = std::abs(N.y) < 0.999f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 T = glm::normalize(glm::cross(up, N)), B = glm::cross(N, T);
    glm::vec3 sum(0.0f);
    float weight = 0.0f;
    for (int i = 0; i < kSamples; ++i) {
        const float u1 = (i + 0.5f) / kSamples, u2 = vitrine::radicalInverse2(uint32_t(i));
        const float cosT = std::sqrt((1.0f - u1) / (1.0f + (a2 - 1.0f) * u1)), sinT = std::sqrt(1.0f - cosT * cosT);
        const float ph = 2.0f * kPi * u2;
        const glm::vec3 H = T * (sinT * std::cos(ph)) + B * (sinT * std::sin(ph)) + N * cosT;
        const glm::vec3 L = 2.0f * glm::dot(N, H) * H - N;
        const float NoL = glm::dot(N, L);
        if (NoL <= 0.0f) continue;
        // pdf(L) = D(NoH) / 4 with N = V; read the pyramid level whose texels match 1/(M pdf).
        const float d = cosT * cosT * (a2 - 1.0f) + 1.0f, D = a2 / (kPi * d * d);
        const float sampleSolidAngle = 1.0f / (float(kSamples) * D * 0.25f);
        const float lod = std::clamp(0.5f * std::log2(sampleSolidAngle / texelSolidAngle0) + 1.0f, 0.0f, float(levels - 1));
        const int l0 = int(lod);
        const int l1 = std::min(l0 + 1, levels - 1);
        sum += glm::mix(sampleLatLong(pyramid[size_t(l0)], L), sampleLatLong(pyramid[size_t(l1)], L), lod - float(l0)) * NoL;
        weight += NoL;
    }
    return weight > 0 ? sum / weight : glm::vec3(0.0f);
}

// The pyramid level of the lat-long map whose texels best match a solid angle (bilinear between two).
glm::vec3 resample(const std::vector<ImageData>& pyramid, const glm::vec3& d, float solidAngle, float texelSolidAngle0) {
    const int levels = int(pyramid.size());
    const float lod = std::clamp(0.5f * std::log2(solidAngle / texelSolidAngle0), 0.0f, float(levels - 1));
    const int l0 = int(lod), l1 = std::min(l0 + 1, levels - 1);
    return glm::mix(sampleLatLong(pyramid[size_t(l0)], d), sampleLatLong(pyramid[size_t(l1)], d), lod - float(l0));
}

} // namespace

glm::vec3 cubeDirection(int face, float s, float t) {
    const float sc = 2.0f * s - 1.0f, tc = 2.0f * t - 1.0f;
    glm::vec3 d;
    switch (face) {
    case 0: d = {1.0f, -tc, -sc}; break;
    case 1: d = {-1.0f, -tc, sc}; break;
    case 2: d = {sc, 1.0f, tc}; break;
    case 3: d = {sc, -1.0f, -tc}; break;
    case 4: d = {sc, -tc, 1.0f}; break;
    default: d = {-sc, -tc, -1.0f}; break;
    }
    return glm::normalize(d);
}

int cubeFaceSize(const ImageData& equirect) {
    int n = 128;
    while (n < 256 && n < equirect.width / 4) n *= 2;
    return n;
}

constexpr int kSmallestFace = 8;

std::vector<std::array<ImageData, 6>> prefilterGgxCube(const ImageData& map, int faceSize) {
    std::vector<ImageData> pyramid{map};
    while (pyramid.back().width > 1 || pyramid.back().height > 1) pyramid.push_back(halve(pyramid.back()));
    const float texelSolidAngle0 = 4.0f * kPi / (float(map.width) * float(map.height));
    // Down to 8x8 faces: 1x1 faces would show the cube's six faces on the roughest surfaces.
    int levels = 1;
    while ((faceSize >> levels) >= kSmallestFace) ++levels;
    std::vector<std::array<ImageData, 6>> out;
    for (int k = 0; k < levels; ++k) {
        const int n = std::max(1, faceSize >> k);
        const float r = float(k) / float(levels - 1), alpha = std::max(r * r, 1e-3f), a2 = alpha * alpha;
        const float texelSolidAngle = 4.0f * kPi / (6.0f * float(n) * float(n));
        std::array<ImageData, 6> faces;
        for (int f = 0; f < 6; ++f) {
            ImageData level(n, n, 4, PixelType::F32);
            float* dst = reinterpret_cast<float*>(level.bytes.data());
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::vec3 N = cubeDirection(f, (x + 0.5f) / float(n), (y + 0.5f) / float(n));
                    // Level 0 (roughness 0) is the map itself, resampled without aliasing.
                    const glm::vec3 v = k == 0 ? resample(pyramid, N, texelSolidAngle, texelSolidAngle0)
                                               : ggxRadiance(pyramid, N, a2, texelSolidAngle0);
                    float* p = dst + (size_t(y) * n + x) * 4;
                    p[0] = v.x, p[1] = v.y, p[2] = v.z, p[3] = 1.0f;
                }
            faces[size_t(f)] = std::move(level);
        }
        out.push_back(std::move(faces));
    }
    return out;
}

ImageData studioEnvironment() {
    ImageData img(256, 128, 4, PixelType::F32);
    // A soft-edged rectangular light in (azimuth, elevation) degrees; azimuth 0 is the image centre (-Z).
    auto box = [](float az, float el, float az0, float el0, float halfAz, float halfEl) {
        const float da = std::abs(std::remainder(az - az0, 360.0f)) - halfAz, de = std::abs(el - el0) - halfEl;
        const float edge = 4.0f; // degrees of soft falloff
        return std::clamp(1.0f - std::max(da, 0.0f) / edge, 0.0f, 1.0f) * std::clamp(1.0f - std::max(de, 0.0f) / edge, 0.0f, 1.0f);
    };
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const float el = 90.0f - (y + 0.5f) / img.height * 180.0f;
            const float az = ((x + 0.5f) / img.width - 0.5f) * 360.0f;
            float L = el >= 0 ? 0.35f - 0.15f * (el / 90.0f) : 0.12f;
            L += 6.0f * box(az, el, -35.0f, 50.0f, 25.0f, 15.0f);  // key, above front-left
            L += 3.0f * box(az, el, 150.0f, 20.0f, 6.0f, 25.0f);   // rim, behind right
            L += 1.2f * box(az, el, 80.0f, 10.0f, 15.0f, 20.0f);   // fill, right
            for (int c = 0; c < 3; ++c) img.set(x, y, c, L);
            img.set(x, y, 3, 1.0f);
        }
    return img;
}

std::array<glm::vec3, 9> irradianceSh(const ImageData& img) {
    std::array<double, 27> acc{};
    const int w = img.width, h = img.height;
    for (int y = 0; y < h; ++y) {
        const float theta = (y + 0.5f) / h * kPi;
        // Solid angle of one texel of the latitude-longitude map.
        const float dOmega = (2.0f * kPi / w) * (kPi / h) * std::sin(theta);
        for (int x = 0; x < w; ++x) {
            const float phi = ((x + 0.5f) / w - 0.5f) * 2.0f * kPi;
            // Inverse of environment.glsl's equirectUv().
            const glm::vec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
            const auto basis = shBasis(d);
            for (int c = 0; c < 3; ++c) {
                const double L = img.get(x, y, c) * dOmega;
                for (int k = 0; k < 9; ++k) acc[k * 3 + c] += L * basis[k];
            }
        }
    }
    // Convolution with the clamped cosine: A0 = pi, A1 = 2pi/3, A2 = pi/4 (Eq. 8), then / pi.
    const float band[9] = {1.0f, 2.0f / 3.0f, 2.0f / 3.0f, 2.0f / 3.0f, 0.25f, 0.25f, 0.25f, 0.25f, 0.25f};
    std::array<glm::vec3, 9> sh{};
    for (int k = 0; k < 9; ++k)
        sh[k] = glm::vec3(float(acc[k * 3]), float(acc[k * 3 + 1]), float(acc[k * 3 + 2])) * band[k];
    return sh;
}

std::vector<glm::vec2> dfgTable(int size, int samples) {
    std::vector<glm::vec2> out(size_t(size) * size);
    for (int j = 0; j < size; ++j) {
        const float r = float(j) / float(size - 1);
        const float alpha = std::max(r * r, 1e-4f), a2 = alpha * alpha;
        for (int i = 0; i < size; ++i) {
            const float NoV = std::max(float(i) / float(size - 1), 1e-3f);
            const glm::vec3 V(std::sqrt(1.0f - NoV * NoV), 0.0f, NoV);
            double A = 0, B = 0;
            for (int s = 0; s < samples; ++s) {
                // GGX importance sampling of H (Karis 2013, "ImportanceSampleGGX").
                const float u1 = (s + 0.5f) / samples, u2 = vitrine::radicalInverse2(uint32_t(s));
                const float phi = 2.0f * kPi * u2;
                const float cosT = std::sqrt((1.0f - u1) / (1.0f + (a2 - 1.0f) * u1));
                const float sinT = std::sqrt(1.0f - cosT * cosT);
                const glm::vec3 H(sinT * std::cos(phi), sinT * std::sin(phi), cosT);
                const float VoH = glm::dot(V, H);
                const glm::vec3 L = 2.0f * VoH * H - V;
                const float NoL = L.z, NoH = H.z;
                if (NoL <= 0.0f || VoH <= 0.0f) continue;
                const float gv = NoL * std::sqrt(NoV * NoV * (1.0f - a2) + a2);
                const float gl = NoV * std::sqrt(NoL * NoL * (1.0f - a2) + a2);
                const float vis = 0.5f / (gv + gl);
                // pdf(L) = D NoH / (4 VoH)  =>  f cos / pdf = F * 4 * vis * NoL * VoH / NoH.
                const float gVis = 4.0f * vis * NoL * VoH / NoH;
                const float fc = std::pow(1.0f - VoH, 5.0f);
                A += (1.0f - fc) * gVis;
                B += fc * gVis;
            }
            out[size_t(j) * size + i] = glm::vec2(float(A / samples), float(B / samples));
        }
    }
    return out;
}

Result<EnvironmentData> loadEnvironment(const EnvironmentSpec& spec, bool useDefault) {
    EnvironmentData env;
    env.intensity = spec.intensity;
    env.rotation = spec.rotationDeg * kPi / 180.0f;
    if (!std::isfinite(spec.intensity) || spec.intensity < 0) return makeError("environment intensity must be a finite number >= 0");
    EnvironmentSpec::Kind kind = spec.kind;
    glm::vec3 radiance = spec.radiance;
    if (kind == EnvironmentSpec::Kind::Default) {
        kind = useDefault ? EnvironmentSpec::Kind::Uniform : EnvironmentSpec::Kind::None;
        radiance = glm::vec3(kDefaultAmbient);
    }
    switch (kind) {
    case EnvironmentSpec::Kind::None:
    case EnvironmentSpec::Kind::Default: env.mode = gpu::kEnvNone; return env;
    case EnvironmentSpec::Kind::Uniform:
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(radiance[c]) || radiance[c] < 0) return makeError("uniform environment radiance must be finite and >= 0");
        env.mode = gpu::kEnvUniform;
        env.uniformRadiance = radiance;
        for (auto& c : env.sh) c = glm::vec3(0.0f);
        env.sh[0] = radiance / 0.282095f; // a constant L projects onto the DC term only
        return env;
    case EnvironmentSpec::Kind::Map:
    case EnvironmentSpec::Kind::Studio: break;
    }
    auto img = kind == EnvironmentSpec::Kind::Studio ? Result<ImageData>(studioEnvironment()) : readImage(spec.file);
    if (!img) return img.error();
    if (img->width != 2 * img->height)
        return makeError(spec.file.string() + ": an equirectangular environment must be twice as wide as it is high (got " +
                         std::to_string(img->width) + "x" + std::to_string(img->height) + ")");
    ImageData rgba(img->width, img->height, 4, PixelType::F32);
    for (int y = 0; y < img->height; ++y)
        for (int x = 0; x < img->width; ++x) {
            for (int c = 0; c < 3; ++c) {
                const float v = img->get(x, y, std::min(c, img->channels - 1));
                if (!std::isfinite(v) || v < 0)
                    return makeError(spec.file.string() + ": pixel (" + std::to_string(x) + "," + std::to_string(y) +
                                     ") has a NaN, infinite or negative radiance");
                rgba.set(x, y, c, v);
            }
            rgba.set(x, y, 3, 1.0f);
        }
    env.mode = gpu::kEnvMap;
    env.sh = irradianceSh(rgba);
    env.cube = prefilterGgxCube(rgba, cubeFaceSize(rgba));
    env.map = std::move(rgba);
    return env;
}

} // namespace vitrine::render
