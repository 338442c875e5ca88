#include "mvs_scene.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace vitrine::test::mvs {

namespace {

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 scale(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
Vec3 unit(const Vec3& a) { return scale(1.0 / std::sqrt(dot(a, a)), a); }

// Value noise on the integer lattice, smoothstep-interpolated (Perlin 1985's value variant).
double lattice(int x, int y, int z) {
    std::uint32_t h = std::uint32_t(x) * 73856093u ^ std::uint32_t(y) * 19349663u ^ std::uint32_t(z) * 83492791u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    return double(h & 0xffffff) / double(0xffffff);
}
double valueNoise(const Vec3& p) {
    const int x0 = int(std::floor(p[0])), y0 = int(std::floor(p[1])), z0 = int(std::floor(p[2]));
    auto s = [](double t) { return t * t * (3 - 2 * t); };
    const double fx = s(p[0] - x0), fy = s(p[1] - y0), fz = s(p[2] - z0);
    double v = 0;
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx)
                v += (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy) * (dz ? fz : 1 - fz) * lattice(x0 + dx, y0 + dy, z0 + dz);
    return v;
}
double texture(const Scene& scene, const Vec3& p, int object) {
    double v = 0, amp = 0.5, period = scene.texturePeriod, total = 0;
    for (int o = 0; o < 5; ++o) {
        const Vec3 q = scale(1.0 / period, add(p, {17.0 * object, 31.0 * object, 7.0 * object}));
        v += amp * valueNoise(q);
        total += amp;
        amp *= 0.7;
        period *= 0.5;
    }
    return std::clamp(0.1 + 0.8 * (v / total - 0.5) * 2.2 + 0.4, 0.02, 0.98);
}

} // namespace

Hit castRay(const Scene& scene, const Vec3& origin, const Vec3& dir) {
    Hit best;
    best.t = 1e300;
    int id = 0;
    for (const Plane& pl : scene.planes) {
        const double den = dot(pl.normal, dir);
        if (std::abs(den) > 1e-12) {
            const double t = dot(pl.normal, sub(pl.point, origin)) / den;
            if (t > 1e-6 && t < best.t) best = {true, t, add(origin, scale(t, dir)), unit(pl.normal), id};
        }
        ++id;
    }
    for (const Sphere& sp : scene.spheres) {
        const Vec3 oc = sub(origin, sp.centre);
        const double b = dot(oc, dir), a = dot(dir, dir), c = dot(oc, oc) - sp.radius * sp.radius;
        const double disc = b * b - a * c;
        if (disc >= 0) {
            const double t = (-b - std::sqrt(disc)) / a;
            if (t > 1e-6 && t < best.t) {
                const Vec3 p = add(origin, scale(t, dir));
                best = {true, t, p, unit(sub(p, sp.centre)), id};
            }
        }
        ++id;
    }
    if (best.ok) {
        if (dot(best.normal, dir) > 0) best.normal = scale(-1, best.normal);
    }
    return best;
}

pipeline::mvs::View lookAt(const Vec3& eye, const Vec3& target, double f, int width, int height) {
    pipeline::mvs::View v;
    const Vec3 z = unit(sub(target, eye));
    const Vec3 x = unit(cross(z, {0, 1, 0})); // world +Y up; image y (camera y) points down
    const Vec3 y = cross(z, x);
    for (int k = 0; k < 3; ++k) {
        v.R[size_t(k)] = x[size_t(k)];
        v.R[size_t(3 + k)] = y[size_t(k)];
        v.R[size_t(6 + k)] = z[size_t(k)];
    }
    for (int r = 0; r < 3; ++r) v.t[size_t(r)] = -(v.R[size_t(3 * r)] * eye[0] + v.R[size_t(3 * r + 1)] * eye[1] + v.R[size_t(3 * r + 2)] * eye[2]);
    v.fx = v.fy = f;
    v.cx = 0.5 * (width - 1);
    v.cy = 0.5 * (height - 1);
    v.width = width;
    v.height = height;
    return v;
}

Vec3 cameraCentre(const pipeline::mvs::View& v) {
    Vec3 c{};
    for (int a = 0; a < 3; ++a) c[size_t(a)] = -(v.R[size_t(a)] * v.t[0] + v.R[size_t(3 + a)] * v.t[1] + v.R[size_t(6 + a)] * v.t[2]);
    return c;
}

namespace {
Vec3 worldRay(const pipeline::mvs::View& v, double u, double w) {
    const Vec3 c{(u - v.cx) / v.fx, (w - v.cy) / v.fy, 1.0};
    // R^T c
    return {v.R[0] * c[0] + v.R[3] * c[1] + v.R[6] * c[2], v.R[1] * c[0] + v.R[4] * c[1] + v.R[7] * c[2],
            v.R[2] * c[0] + v.R[5] * c[1] + v.R[8] * c[2]};
}
} // namespace

void render(const Scene& scene, pipeline::mvs::View& v, std::uint32_t seed) {
    constexpr int kSs = 4;
    v.image.assign(size_t(v.width) * size_t(v.height), 0.0f);
    const Vec3 eye = cameraCentre(v);
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, scene.noiseSigma);
    for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x) {
            double sum = 0;
            for (int sy = 0; sy < kSs; ++sy)
                for (int sx = 0; sx < kSs; ++sx) {
                    const double u = x - 0.5 + (sx + 0.5) / kSs, w = y - 0.5 + (sy + 0.5) / kSs;
                    const Hit h = castRay(scene, eye, worldRay(v, u, w));
                    if (h.ok) sum += texture(scene, h.point, h.object);
                }
            v.image[size_t(y) * size_t(v.width) + size_t(x)] = float(std::clamp(sum / (kSs * kSs) + noise(rng), 0.0, 1.0));
        }
}

Truth truthFor(const Scene& scene, const std::vector<pipeline::mvs::View>& views, int ref) {
    const pipeline::mvs::View& v = views[size_t(ref)];
    Truth t;
    const size_t n = size_t(v.width) * size_t(v.height);
    t.depth.assign(n, 0.0f);
    t.normal.assign(3 * n, 0.0f);
    t.object.assign(n, -1);
    t.covisible.assign(n, 0);
    const Vec3 eye = cameraCentre(v);
    for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x) {
            const size_t i = size_t(y) * size_t(v.width) + size_t(x);
            const Hit h = castRay(scene, eye, worldRay(v, x, y));
            if (!h.ok) continue;
            const Vec3 pc = sub(h.point, eye);
            t.depth[i] = float(v.R[6] * pc[0] + v.R[7] * pc[1] + v.R[8] * pc[2]);
            for (int r = 0; r < 3; ++r)
                t.normal[3 * i + size_t(r)] = float(v.R[size_t(3 * r)] * h.normal[0] + v.R[size_t(3 * r + 1)] * h.normal[1] +
                                                    v.R[size_t(3 * r + 2)] * h.normal[2]);
            t.object[i] = h.object;
            for (size_t s = 0; s < views.size(); ++s) {
                if (int(s) == ref) continue;
                const pipeline::mvs::View& o = views[s];
                const Vec3 e = cameraCentre(o);
                const Vec3 d = sub(h.point, e);
                const double zc = o.R[6] * d[0] + o.R[7] * d[1] + o.R[8] * d[2];
                if (zc <= 0) continue;
                const double u = o.fx * (o.R[0] * d[0] + o.R[1] * d[1] + o.R[2] * d[2]) / zc + o.cx;
                const double w = o.fy * (o.R[3] * d[0] + o.R[4] * d[1] + o.R[5] * d[2]) / zc + o.cy;
                if (u < 0 || w < 0 || u > o.width - 1 || w > o.height - 1) continue;
                const Hit back = castRay(scene, e, d);
                if (back.ok && std::abs(back.t - 1.0) < 1e-4) {
                    t.covisible[i] = 1;
                    break;
                }
            }
        }
    return t;
}

Accuracy measure(const pipeline::mvs::DepthMap& map, const Truth& truth, double focal, double baseline, int object) {
    Accuracy a;
    std::vector<double> px, deg;
    int bad = 0;
    for (size_t i = 0; i < truth.depth.size(); ++i) {
        if (!truth.covisible[i] || (object >= 0 && truth.object[i] != object)) continue;
        ++a.covisible;
        const float z = map.depth[i];
        if (!(z > 0)) continue;
        ++a.valid;
        const double e = focal * baseline * std::abs(1.0 / z - 1.0 / truth.depth[i]);
        px.push_back(e);
        if (e > 1.0) ++bad;
        double d = 0;
        for (int k = 0; k < 3; ++k) d += double(map.normal[3 * i + size_t(k)]) * truth.normal[3 * i + size_t(k)];
        deg.push_back(std::acos(std::clamp(d, -1.0, 1.0)) * 180.0 / M_PI);
    }
    auto pct = [](std::vector<double>& v, double q) {
        if (v.empty()) return 1e9;
        auto it = v.begin() + std::ptrdiff_t(q * double(v.size() - 1));
        std::nth_element(v.begin(), it, v.end());
        return *it;
    };
    a.medianPx = pct(px, 0.5);
    a.p90Px = pct(px, 0.9);
    a.medianNormalDeg = pct(deg, 0.5);
    a.p90NormalDeg = pct(deg, 0.9);
    a.completeness = a.covisible ? double(a.valid) / a.covisible : 0;
    a.outliers = a.valid ? double(bad) / a.valid : 1;
    return a;
}

} // namespace vitrine::test::mvs
