// Area-uniform samples of a photo set's true surface and their distances to a point cloud
// (surface_samples.h).
#include "surface_samples.h"

#include "vitrine/pipeline/master/aabb_tree.h"

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace vitrine::test {

std::vector<SurfaceSample> visibleSurfaceSamples(const PhotoSet& set, size_t count, int minCameras,
                                                 double turntableRadiusMm, unsigned seed) {
    const auto& m = set.surface;
    std::vector<double> cumulative(m.faces.size());
    double total = 0;
    for (size_t f = 0; f < m.faces.size(); ++f) {
        const glm::dvec3 a = m.positions[m.faces[f][0]], b = m.positions[m.faces[f][1]],
                         c = m.positions[m.faces[f][2]];
        total += 0.5 * glm::length(glm::cross(b - a, c - a));
        cumulative[f] = total;
    }
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<SurfaceSample> all(count);
    for (SurfaceSample& s : all) {
        const size_t f = size_t(std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total) -
                                cumulative.begin());
        const size_t face = std::min(f, m.faces.size() - 1);
        double r1 = u(rng), r2 = u(rng);
        if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
        const glm::dvec3 a = m.positions[m.faces[face][0]], b = m.positions[m.faces[face][1]],
                         c = m.positions[m.faces[face][2]];
        s.position = a + r1 * (b - a) + r2 * (c - a);
        s.turntable = face >= set.object.faces.size(); // surface = the object's faces, then the disc's
    }
    tbb::parallel_for(size_t(0), count, [&](size_t i) {
        SurfaceSample& s = all[i];
        if (s.turntable && turntableRadiusMm > 0 &&
            std::hypot(s.position.x, s.position.z) > turntableRadiusMm)
            return;
        s.cameras = camerasSeeing(set, s.position);
    });
    std::vector<SurfaceSample> out;
    for (size_t i = 0; i < count; ++i)
        if (all[i].cameras >= minCameras) out.push_back(all[i]);
    return out;
}

std::vector<double> distancesToPoints(const std::vector<SurfaceSample>& samples,
                                      const std::vector<glm::dvec3>& points) {
    // The points as degenerate triangles: the closest-point tree then answers point-cloud distances.
    pipeline::master::TriMesh cloud;
    for (const glm::dvec3& p : points) {
        const auto i = std::uint32_t(cloud.positions.size());
        cloud.faces.push_back({i, i, i});
        cloud.positions.push_back(p);
    }
    std::vector<double> d(samples.size(), 1e300);
    if (points.empty()) return d;
    const pipeline::master::AabbTree tree(cloud);
    tbb::parallel_for(size_t(0), samples.size(),
                      [&](size_t i) { d[i] = std::sqrt(tree.closest(samples[i].position).distance2); });
    return d;
}

Completeness completenessWithin(const std::vector<SurfaceSample>& samples,
                                const std::vector<double>& distances, double mm) {
    Completeness c;
    size_t inObject = 0, inTable = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
        const bool within = distances[i] <= mm;
        if (samples[i].turntable)
            ++c.turntableSamples, inTable += within;
        else
            ++c.objectSamples, inObject += within;
    }
    c.object = c.objectSamples ? double(inObject) / double(c.objectSamples) : 0.0;
    c.turntable = c.turntableSamples ? double(inTable) / double(c.turntableSamples) : 0.0;
    return c;
}

} // namespace vitrine::test
