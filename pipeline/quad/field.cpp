// Orientation (4-RoSy) and position (4-PoSy) field solvers of the quad remesher (hierarchy.h):
// Gauss-Seidel sweeps colour by colour (each colour in parallel), coarse to fine (IM15 §3, §5).
#include "field_math.h"
#include "hierarchy.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::quad::detail {
namespace {

glm::dvec3 tangentOf(const glm::dvec3& v, const glm::dvec3& n) { return v - n * glm::dot(n, v); }

// A deterministic tangent direction for vertex i (a hash of i), used where no better one exists.
glm::dvec3 someTangent(std::uint32_t i, const glm::dvec3& n) {
    std::uint32_t h = i * 2654435761u;
    h ^= h >> 15;
    const double a = double(h & 0xffff) / 65536.0 * 6.283185307179586;
    const glm::dvec3 u = std::abs(n.x) < 0.9 ? glm::normalize(glm::cross(n, glm::dvec3(1, 0, 0))) : glm::normalize(glm::cross(n, glm::dvec3(0, 1, 0)));
    const glm::dvec3 w = glm::cross(n, u);
    return u * std::cos(a) + w * std::sin(a);
}

glm::dvec3 unitTangent(const glm::dvec3& v, const glm::dvec3& n, std::uint32_t i) {
    const glm::dvec3 t = tangentOf(v, n);
    const double l = glm::length(t);
    return l > 1e-12 ? t / l : someTangent(i, n);
}

bool hasDirection(const Level& l, std::uint32_t i) { return glm::dot(l.cDir[i], l.cDir[i]) > 0; }

template <typename F> void sweep(const Level& l, int iterations, F&& update) {
    for (int it = 0; it < iterations; ++it)
        for (const auto& phase : l.phases)
            tbb::parallel_for(tbb::blocked_range<size_t>(0, phase.size(), 512), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t k = r.begin(); k < r.end(); ++k) update(phase[k]);
            });
}

// Puts o on the constraint of vertex i and on the lattice point nearest p (IM15 eq. 8).
glm::dvec3 constrainAndRound(const Level& l, std::uint32_t i, glm::dvec3 o, double h) {
    const glm::dvec3 &p = l.p[i], &n = l.n[i], &q = l.q[i];
    const glm::dvec3 t = glm::cross(n, q);
    switch (l.kind[i]) {
    case Constraint::Point: return l.cPoint[i] - n * glm::dot(n, l.cPoint[i] - p);
    case Constraint::Line: {
        const bool alongQ = std::abs(glm::dot(l.cDir[i], q)) >= std::abs(glm::dot(l.cDir[i], t));
        const glm::dvec3 u = alongQ ? q : t, v = alongQ ? t : q;
        o += v * glm::dot(l.cPoint[i] - o, v);
        return o + u * (fastRound(glm::dot(p - o, u) / h) * h);
    }
    case Constraint::None: break;
    }
    return latticeRound(o, q, t, h, p);
}

} // namespace

double meanSpacing(const Level& l) {
    double a = 0;
    for (double x : l.area) a += x;
    return l.size() ? std::sqrt(a / (0.8660254037844386 * double(l.size()))) : 0.0;
}

int sweepsFor(const Level& l, double h, int iterations, int fineIterations) {
    return 3.0 * meanSpacing(l) < h ? std::min(iterations, fineIterations) : iterations;
}

void solveOrientation(std::vector<Level>& levels, double h, int iterations, int fineIterations) {
    for (size_t li = levels.size(); li-- > 0;) {
        Level& l = levels[li];
        l.q.resize(l.size());
        const Level* coarse = li + 1 < levels.size() ? &levels[li + 1] : nullptr;
        tbb::parallel_for(size_t(0), l.size(), [&](size_t v) {
            const std::uint32_t i = std::uint32_t(v);
            if (hasDirection(l, i)) l.q[i] = unitTangent(l.cDir[i], l.n[i], i);
            else l.q[i] = unitTangent(coarse ? coarse->q[l.parent[i]] : someTangent(i, l.n[i]), l.n[i], i);
        });
        // Small coarse levels (up to 100k vertices) are cheap: sweep them 4x longer, which removes
        // spurious singularity pairs (on the test torus: 91.5 % quads instead of 89.8 %).
        const int sweeps = li > 0 && l.size() <= 20000 ? 4 * iterations : sweepsFor(l, h, iterations, fineIterations);
        sweep(l, sweeps, [&](std::uint32_t i) {
            if (hasDirection(l, i)) return;
            const glm::dvec3 ni = l.n[i];
            glm::dvec3 sum = l.q[i];
            double w = 0;
            for (std::uint32_t k = l.adjStart[i]; k < l.adjStart[i + 1]; ++k) {
                const std::uint32_t j = l.adj[k];
                const auto [a, b] = compatOrientation(sum, ni, l.q[j], l.n[j]);
                sum = tangentOf(a * w + b, ni);
                const double len = glm::length(sum);
                sum = len > 1e-12 ? sum / len : l.q[i];
                w += 1;
            }
            if (!l.kDir.empty() && l.kWeight[i] > 0) { // principal curvature as one more, weighted neighbour
                const auto [a, b] = compatOrientation(sum, ni, l.kDir[i], ni);
                sum = tangentOf(a * w + b * l.kWeight[i], ni);
                const double len = glm::length(sum);
                sum = len > 1e-12 ? sum / len : l.q[i];
            }
            l.q[i] = sum;
        });
    }
    // Restrict the fine solution to the coarse levels (used to start the position field there).
    for (size_t li = 1; li < levels.size(); ++li) {
        Level& c = levels[li];
        const Level& f = levels[li - 1];
        tbb::parallel_for(size_t(0), c.size(), [&](size_t v) {
            const auto [a, b] = c.children[v];
            glm::dvec3 s = f.q[a];
            if (b != kNone) {
                const auto [x, y] = compatOrientation(f.q[a], f.n[a], f.q[b], f.n[b]);
                s = x * f.area[a] + y * f.area[b];
            }
            c.q[v] = unitTangent(s, c.n[v], std::uint32_t(v));
        });
    }
}

void solvePosition(std::vector<Level>& levels, double h, int iterations, int fineIterations) {
    for (size_t li = levels.size(); li-- > 0;) {
        Level& l = levels[li];
        l.o.resize(l.size());
        const Level* coarse = li + 1 < levels.size() ? &levels[li + 1] : nullptr;
        tbb::parallel_for(size_t(0), l.size(), [&](size_t v) {
            const std::uint32_t i = std::uint32_t(v);
            glm::dvec3 o = coarse ? coarse->o[l.parent[i]] : l.p[i];
            o -= l.n[i] * glm::dot(l.n[i], o - l.p[i]);
            l.o[i] = constrainAndRound(l, i, o, h);
        });
        sweep(l, sweepsFor(l, h, iterations, fineIterations), [&](std::uint32_t i) {
            if (l.kind[i] == Constraint::Point) return;
            const glm::dvec3 &pi = l.p[i], &ni = l.n[i], &qi = l.q[i];
            glm::dvec3 sum = l.o[i];
            double w = 0;
            for (std::uint32_t k = l.adjStart[i]; k < l.adjStart[i + 1]; ++k) {
                const std::uint32_t j = l.adj[k];
                const auto [a, b] = compatPosition(pi, ni, qi, sum, l.p[j], l.n[j], l.q[j], l.o[j], h);
                sum = (a * w + b) / (w + 1);
                sum -= ni * glm::dot(ni, sum - pi);
                w += 1;
            }
            l.o[i] = constrainAndRound(l, i, sum, h);
        });
    }
}

} // namespace vitrine::pipeline::quad::detail
