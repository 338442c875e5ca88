#pragma once
// A bounding-volume hierarchy over a TriMesh's triangles for closest-point queries (the distance
// measurements and the remesher's projection onto the input). Median split on the longest axis of
// the centroids, 4 triangles per leaf; the query visits the nearer child first and prunes boxes
// farther than the best distance found (Ericson 2005, "Real-Time Collision Detection" §6.5, §5.1.5).
// The tree keeps a reference to the mesh: the mesh must outlive it and not change.
#include "vitrine/pipeline/master/tri_mesh.h"

namespace vitrine::pipeline::master {

struct ClosestPoint {
    glm::dvec3 point{0.0};
    glm::dvec3 bary{0.0};  // barycentric coordinates in `face`
    std::uint32_t face = 0;
    double distance2 = 1e300; // squared distance, mm^2
};

// The closest point to p on triangle (a, b, c), with barycentric coordinates.
ClosestPoint closestPointOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

class AabbTree {
public:
    explicit AabbTree(const TriMesh& mesh);
    // Closest point on the mesh. Thread-safe (const). maxDistance2 prunes: returns distance2 = 1e300
    // when nothing is closer than that.
    ClosestPoint closest(const glm::dvec3& p, double maxDistance2 = 1e300) const;
    // Whether some triangle lies within sqrt(maxDistance2) of p (stops at the first one found).
    bool within(const glm::dvec3& p, double maxDistance2) const;
    // Colour at a surface point (barycentric interpolation), or white when the mesh has none.
    glm::vec4 colorAt(const ClosestPoint& c) const;
    const TriMesh& mesh() const { return m_mesh; }

private:
    struct Node {
        glm::dvec3 min, max;
        std::uint32_t first, count; // leaf: triangle range in m_order; inner: count = 0, first = right child
    };
    const TriMesh& m_mesh;
    std::vector<Node> m_nodes;
    std::vector<std::uint32_t> m_order;
    std::uint32_t build(std::uint32_t first, std::uint32_t count, std::vector<glm::dvec3>& centroids);
};

// One-sided distances from the sample points (every vertex of `from` and every face centroid) to
// the surface of `to`'s tree, in mm.
struct DistanceStats {
    double max = 0, mean = 0, rms = 0;
    size_t samples = 0;
};
DistanceStats distanceToSurface(const TriMesh& from, const AabbTree& to);

} // namespace vitrine::pipeline::master
