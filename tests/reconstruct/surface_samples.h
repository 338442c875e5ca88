#pragma once
// Completeness in the DTU benchmark's sense (Aanæs et al. 2016): the fraction of the true surface that a
// reconstruction comes within a distance of. The true surface of a photo set (photo_set.h) is sampled
// uniformly by area, each sample kept only where enough cameras see it, and tagged as the object's or the
// turntable's, so that the two are reported apart.
#include "photo_set.h"

#include <glm/vec3.hpp>

#include <vector>

namespace vitrine::test {

struct SurfaceSample {
    glm::dvec3 position{0.0};
    bool turntable = false;
    int cameras = 0; // how many cameras see it (camerasSeeing)
};

// `count` area-uniform samples of set.surface (deterministic for a seed), of which those seen by at
// least `minCameras` cameras (camerasSeeing) are returned. Turntable samples are kept only within
// `turntableRadiusMm` of the axis (0: all of the disc).
std::vector<SurfaceSample> visibleSurfaceSamples(const PhotoSet& set, size_t count, int minCameras,
                                                 double turntableRadiusMm = 0, unsigned seed = 7);

// Distances (mm) from the samples to the nearest of `points`, in the samples' order.
std::vector<double> distancesToPoints(const std::vector<SurfaceSample>& samples,
                                      const std::vector<glm::dvec3>& points);

struct Completeness {
    double object = 0, turntable = 0; // fraction of the samples within the distance
    size_t objectSamples = 0, turntableSamples = 0;
};
Completeness completenessWithin(const std::vector<SurfaceSample>& samples,
                                const std::vector<double>& distances, double mm);

} // namespace vitrine::test
