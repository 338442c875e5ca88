#pragma once
// Half-edge mesh for the remesher (private to pipeline/master). Half-edges come in pairs, so the
// opposite of h is h ^ 1 and edge e owns half-edges 2e and 2e+1 (as in OpenMesh). Boundary
// half-edges exist and have face -1; a boundary vertex's outgoing half-edge is a boundary one.
// Deleted elements are flagged and skipped; compact() is not needed because toTriMesh() renumbers.
#include "vitrine/pipeline/master/tri_mesh.h"

#include <cstdint>
#include <vector>

namespace vitrine::pipeline::master::detail {

class HalfedgeMesh {
public:
    // Requires an oriented 2-manifold (repairMesh's output). Error otherwise.
    static Result<HalfedgeMesh> build(const TriMesh& mesh);
    // faceOrigin (optional): for each output face, the half-edge mesh face it came from.
    TriMesh toTriMesh(std::vector<int>* faceOrigin = nullptr) const;

    // Topology.
    int to(int h) const { return m_heTo[h]; }
    int from(int h) const { return m_heTo[h ^ 1]; }
    int next(int h) const { return m_heNext[h]; }
    int face(int h) const { return m_heFace[h]; }
    static int opp(int h) { return h ^ 1; }
    int out(int v) const { return m_vOut[v]; }
    int faceHalfedge(int f) const { return m_fHe[f]; }
    bool isBoundary(int h) const { return m_heFace[h] < 0; }
    bool isBoundaryEdge(int e) const { return m_heFace[2 * e] < 0 || m_heFace[2 * e + 1] < 0; }
    bool isBoundaryVertex(int v) const { return m_vOut[v] >= 0 && m_heFace[m_vOut[v]] < 0; }
    int valence(int v) const;
    int vertexCount() const { return int(pos.size()); }
    int edgeCount() const { return int(m_heTo.size() / 2); }
    int faceCount() const { return int(m_fHe.size()); }
    bool vertexDeleted(int v) const { return m_vOut[v] == -2; }
    bool edgeDeleted(int e) const { return m_heTo[2 * e] < 0; }
    bool faceDeleted(int f) const { return m_fHe[f] < 0; }
    size_t liveFaces() const { return m_liveFaces; }

    // Calls f(outgoing half-edge) for each half-edge leaving v.
    template <typename F> void forOutgoing(int v, F&& f) const {
        const int h0 = m_vOut[v];
        if (h0 < 0) return;
        int h = h0, guard = 0;
        do {
            f(h);
            h = m_heNext[h ^ 1];
        } while (h != h0 && ++guard < 100000);
    }

    // Operations (Botsch & Kobbelt 2004 §3). Each keeps the mesh a valid oriented manifold.
    int splitEdge(int h, const glm::dvec3& p);         // returns the new vertex
    int splitFace(int f, const glm::dvec3& p);         // 1-to-3 at p; returns the new vertex
    bool collapseOk(int h) const;                     // link condition (Dey et al. 1999) + boundary rules
    void collapse(int h);                             // removes from(h), keeps to(h)
    bool flipOk(int e) const;
    void flip(int e);

    // Per-element data.
    std::vector<glm::dvec3> pos;
    std::vector<glm::vec4> color;          // empty when the mesh has none
    std::vector<std::uint8_t> edgeFeature; // 1: a sharp feature (never flipped, kept by collapses)
    std::vector<std::uint8_t> vertexLock;  // 0 free, 1 on a feature curve or boundary, 2 corner
    bool hasColor = false;

private:
    int newEdge();
    int prevBoundary(int h) const; // the boundary half-edge whose next is h
    void fixOutgoing(int v);       // make m_vOut[v] a boundary half-edge if there is one

    std::vector<int> m_heTo, m_heNext, m_heFace;
    std::vector<int> m_vOut; // -1 isolated, -2 deleted
    std::vector<int> m_fHe;  // -1 deleted
    size_t m_liveFaces = 0;
};

} // namespace vitrine::pipeline::master::detail
