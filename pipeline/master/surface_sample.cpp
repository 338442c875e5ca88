// Area-uniform sampling and the dense one-sided distance (see surface_sample.h).
#include "vitrine/pipeline/master/surface_sample.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace vitrine::pipeline::master {

std::vector<glm::dvec3> areaUniformSamples(const TriMesh& m, size_t count, std::uint64_t seed) {
    std::vector<glm::dvec3> pts;
    std::vector<double> cum(m.faces.size());
    double total = 0;
    for (size_t f = 0; f < m.faces.size(); ++f) {
        const auto& t = m.faces[f];
        total += 0.5 * glm::length(glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]));
        cum[f] = total;
    }
    if (!(total > 0)) return pts;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    pts.reserve(count);
    for (size_t i = 0; i < count; ++i) {
        const double r = u01(rng) * total;
        size_t f = size_t(std::lower_bound(cum.begin(), cum.end(), r) - cum.begin());
        f = std::min(f, cum.size() - 1);
        const double s = std::sqrt(u01(rng)), t = u01(rng);
        const auto& tri = m.faces[f];
        pts.push_back((1 - s) * m.positions[tri[0]] + s * (1 - t) * m.positions[tri[1]] + s * t * m.positions[tri[2]]);
    }
    return pts;
}

DenseDistanceStats denseDistanceToSurface(const TriMesh& from, const AabbTree& to, double bound, const DenseDistanceSettings& settings) {
    const std::vector<glm::dvec3> pts = areaUniformSamples(from, settings.samples, settings.seed);
    const size_t nr = pts.size(), nv = from.positions.size(), nf = from.faces.size();
    struct Acc { double max = 0, sum = 0, sum2 = 0; size_t beyond = 0; };
    const double bound2 = bound > 0 ? bound * bound : 1e300;
    // Index space: the random points, then the vertices, then the centroids (these two only for the max).
    const Acc acc = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, nr + nv + nf, 1024), Acc{},
        [&](const tbb::blocked_range<size_t>& r, Acc a) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                glm::dvec3 p;
                if (i < nr) p = pts[i];
                else if (i < nr + nv) p = from.positions[i - nr];
                else {
                    const auto& f = from.faces[i - nr - nv];
                    p = (from.positions[f[0]] + from.positions[f[1]] + from.positions[f[2]]) / 3.0;
                }
                const double d2 = to.closest(p).distance2;
                a.max = std::max(a.max, d2);
                if (i < nr) {
                    a.sum += std::sqrt(d2);
                    a.sum2 += d2;
                    a.beyond += d2 > bound2 ? 1 : 0;
                }
            }
            return a;
        },
        [](Acc a, const Acc& b) { a.max = std::max(a.max, b.max); a.sum += b.sum; a.sum2 += b.sum2; a.beyond += b.beyond; return a; });
    DenseDistanceStats s;
    s.samples = nr;
    s.vertexSamples = nv + nf;
    s.max = std::sqrt(acc.max);
    if (nr) {
        s.mean = acc.sum / double(nr);
        s.rms = std::sqrt(acc.sum2 / double(nr));
        s.fractionBeyond = double(acc.beyond) / double(nr);
    }
    return s;
}

} // namespace vitrine::pipeline::master
