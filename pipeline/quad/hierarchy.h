#pragma once
// The multi-resolution graph hierarchy and the field solvers of the quad remesher (private to
// pipeline/quad; quad_remesh.h describes the method). Level 0 is the input's vertex graph.
#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace vitrine::pipeline::quad::detail {

inline constexpr std::uint32_t kNone = 0xffffffffu;

// Constraint of a vertex's fields: none; a line (the lattice must contain the line through `point`
// along `dir`, and the orientation follows `dir`); a point (the lattice contains `point`).
enum class Constraint : std::uint8_t { None, Line, Point };

struct Level {
    std::vector<glm::dvec3> p, n;     // positions (mm) and unit normals
    std::vector<double> area;         // dual area (mm^2)
    std::vector<std::uint32_t> adjStart, adj; // CSR neighbour lists
    std::vector<std::array<std::uint32_t, 2>> children; // vertices of the finer level (kNone: one child)
    std::vector<std::uint32_t> parent;  // vertex of the coarser level (empty on the coarsest)
    std::vector<std::vector<std::uint32_t>> phases; // independent sets (greedy colouring)
    std::vector<Constraint> kind;
    std::vector<glm::dvec3> cPoint, cDir;
    std::vector<glm::dvec3> kDir;     // principal curvature direction (unit tangent), empty: none
    std::vector<double> kWeight;      // its weight in the orientation smoothing (0: isotropic)
    std::vector<glm::dvec3> q, o;     // orientation and position fields

    size_t size() const { return p.size(); }
};

// Builds levels[0] from the adjacency and per-vertex data already in it (p, n, area, adj*, kind,
// cPoint, cDir), then coarsens until at most `minVertices` vertices are left (or 30 levels).
void buildHierarchy(std::vector<Level>& levels, size_t minVertices = 64);

// The mean edge length of a level, estimated from its area and vertex count (a regular triangulation
// with N vertices has about 2N equilateral triangles: A = 2N (sqrt(3)/4) e^2).
double meanSpacing(const Level& l);

// Sweeps for a level: `iterations`, or `fineIterations` on levels whose spacing is under h / 3. Such
// levels are finer than the lattice needs: the field prolonged from the coarser level is already
// smooth at the scale of h, and a few sweeps remove what the prolongation left (docs/quad.md).
int sweepsFor(const Level& l, double h, int iterations, int fineIterations);

// Orientation field, coarse to fine (sweepsFor per level); q of every level is set on return
// (coarse levels hold the restriction of the fine solution).
void solveOrientation(std::vector<Level>& levels, double h, int iterations, int fineIterations);

// Position field for lattice spacing h (mm), coarse to fine; o of every level is set on return.
void solvePosition(std::vector<Level>& levels, double h, int iterations, int fineIterations);

} // namespace vitrine::pipeline::quad::detail
