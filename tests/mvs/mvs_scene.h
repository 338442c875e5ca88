#pragma once
// Synthetic multi-view scenes for the PatchMatch stereo tests and bench (tests/mvs, bench/mvs): analytic
// planes and spheres with a multi-scale value-noise texture fixed in object space, rendered by CPU ray
// casting with supersampling, and the exact depth and normal of every reference pixel.
#include "vitrine/pipeline/mvs/patch_match.h"

#include <array>
#include <cstdint>
#include <vector>

namespace vitrine::test::mvs {

using Vec3 = std::array<double, 3>;

struct Plane {
    Vec3 point, normal; // normal need not be unit
};
struct Sphere {
    Vec3 centre;
    double radius;
};
struct Scene {
    std::vector<Plane> planes;
    std::vector<Sphere> spheres;
    double texturePeriod = 60; // mm, the coarsest octave of the texture (5 octaves, each half the last)
    double noiseSigma = 0.004; // sensor noise added to the rendered images, [0,1] units
};

struct Hit {
    bool ok = false;
    double t = 0; // along the ray
    Vec3 point{}, normal{};
    int object = -1; // planes first, then spheres
};
Hit castRay(const Scene& scene, const Vec3& origin, const Vec3& dir);

// A pinhole camera at `eye` looking at `target`, image y down; focal length f px, centre of the image.
pipeline::mvs::View lookAt(const Vec3& eye, const Vec3& target, double f, int width, int height);
Vec3 cameraCentre(const pipeline::mvs::View& v);

// Renders the view's image (supersampled 4x4, then noise with a fixed seed).
void render(const Scene& scene, pipeline::mvs::View& v, std::uint32_t seed);

// Truth at the reference view's pixel centres: camera z (0 where the ray misses), unit camera-frame
// normal facing the camera, the object hit, and whether some other view sees the same point.
struct Truth {
    std::vector<float> depth, normal;
    std::vector<int> object;
    std::vector<unsigned char> covisible;
};
Truth truthFor(const Scene& scene, const std::vector<pipeline::mvs::View>& views, int ref);

// Accuracy of one depth map against the truth, over the covisible pixels of `object` (-1: all).
struct Accuracy {
    double medianPx = 0, p90Px = 0; // depth error as disparity error, f B |1/z - 1/z_true|, px
    double medianNormalDeg = 0, p90NormalDeg = 0;
    double completeness = 0;      // valid / covisible
    double outliers = 0;          // fraction of the valid pixels whose error exceeds 1 px
    int covisible = 0, valid = 0;
};
Accuracy measure(const pipeline::mvs::DepthMap& map, const Truth& truth, double focal, double baseline, int object = -1);

} // namespace vitrine::test::mvs
