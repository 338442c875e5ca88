#pragma once
// Internal pieces of the projective texturing (pipeline/texture/*.cpp); not a public interface.
#include "vitrine/pipeline/bake/master_rays.h"
#include "vitrine/pipeline/texture/projective.h"

#include <array>
#include <cstdint>
#include <vector>

namespace vitrine::pipeline::texture::detail {

// views.cpp: the camera's projection of a world point X (mm) to photo pixel coordinates (COLMAP's: the
// top-left pixel covers [0,1]^2); false behind the camera. z: camera-frame depth (mm).
bool project(const PhotoView& v, const glm::dvec3& X, glm::dvec2& px, double& z);
bool inside(const PhotoView& v, const glm::dvec2& px, double marginPx);
// Bilinear sample of the photo at pixel coordinates px (clamped to the image), linear RGB.
glm::vec3 sample(const PhotoView& v, const glm::dvec2& px);
// The exact IEC 61966-2-1 decoding of an 8-bit sRGB value.
float decodeSrgb8(std::uint8_t v);
// Log colour, the scale of exposure gains; the floor keeps sensor noise in the darkest colours from
// counting as large ratios (below about 0.03 linear, i.e. sRGB 0.19, differences count as absolute).
inline constexpr float kLogFloor = 0.03f;
inline glm::vec3 logColour(const glm::vec3& c) { return glm::log(glm::max(c, glm::vec3(0.0f)) + glm::vec3(kLogFloor)); }
// Rec. 709 luminance of linear RGB.
inline float luminance(const glm::vec3& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }

// visibility.cpp: per photo, a depth map of the master at 1/scale of the photo's resolution, and each
// depth pixel's distance to a depth discontinuity (a silhouette or an occlusion edge), in photo pixels.
// Also a low-pass copy of the photo (linear, box-filtered by lowScale): the colours the consistency
// check and the levelling compare are those of the surface at a scale every photo resolves, not its
// finest texture, which each photo samples (and aliases) differently.
struct ViewMaps {
    int w = 0, h = 0, scale = 1;
    std::vector<float> depth;          // camera z, mm; +inf where the ray misses the master
    std::vector<std::uint8_t> edgePx;  // distance to the nearest discontinuity, photo px, saturated at 255
    int lw = 0, lh = 0, lowScale = 4;
    std::vector<glm::vec3> low;
};
glm::vec3 sampleLow(const ViewMaps& maps, const glm::dvec2& px);
ViewMaps buildViewMaps(const PhotoView& view, const bake::MasterRays& rays, int scale);
// Whether the master point X, at camera depth z and pixel px, is the surface the photo sees there: its
// depth lies within the range of the 2x2 depth pixels around it, plus a tolerance of two depth pixels'
// footprint (a slanted surface's depth varies across a pixel).
bool visible(const PhotoView& view, const ViewMaps& maps, const glm::dvec2& px, double z);
double edgeDistancePx(const ViewMaps& maps, const glm::dvec2& px);
// Gradient magnitude of the photo's luminance (Sobel, on sRGB-encoded values: the eye's scale), full size.
std::vector<float> sharpnessImage(const PhotoView& view);

// candidates.cpp: the photos that see each face, with their quality and the face's mean colour.
struct Candidate {
    std::int32_t view = -1;
    float quality = 0;   // footprint (px^2) x cos(angle) x discontinuity ramp x relative sharpness
    float sharp = 0;     // mean gradient magnitude over the face's sample points
    glm::vec3 colour{0}; // mean linear colour over the face's sample points
};
using FaceCandidates = std::vector<std::vector<Candidate>>;
// Adds view `vi`'s candidates to every face it sees (faces in parallel; views one at a time).
void addViewCandidates(const master::TriMesh& mesh, const std::vector<glm::dvec3>& faceNormals, const PhotoView& view,
                       std::int32_t vi, const ViewMaps& maps, const std::vector<float>& sharpness,
                       const ProjectSettings& settings, FaceCandidates& out);
// Per photo, its overall gain in log colour against the consensus (the per-face median of all photos),
// then removes the candidates whose gain-compensated colour is an outlier; turns sharpness into relative
// sharpness in the qualities and keeps the best maxCandidates per face, best first. Returns the gains.
std::vector<glm::vec3> filterCandidates(FaceCandidates& faces, size_t views, const ProjectSettings& settings,
                                        size_t* rejected);

// selection.cpp: one photo per face, -1 where none sees it (Potts MRF, min-sum loopy belief propagation).
struct FaceGraph {
    std::vector<std::array<std::int32_t, 3>> neighbours; // across each edge (v0v1, v1v2, v2v0); -1: none
};
FaceGraph buildFaceGraph(const master::TriMesh& mesh);
std::vector<std::int32_t> selectViews(const FaceCandidates& faces, const FaceGraph& graph, const ProjectSettings& settings);

// levelling.cpp: per vertex and label, a log-colour offset (Waechter et al. 2014 §5, global seam levelling).
struct VertexLabels {
    std::vector<std::uint32_t> offset;   // CSR over vertices: entries [offset[v], offset[v+1])
    std::vector<std::int32_t> label;
    std::vector<glm::vec3> gain;         // log-colour offset added to the photo's gain-compensated colour
    std::vector<std::uint8_t> interior;  // 1: every labelled face around the vertex has this label
    int find(std::uint32_t v, std::int32_t l) const {
        for (auto i = offset[v]; i < offset[v + 1]; ++i)
            if (label[i] == l) return int(i);
        return -1;
    }
};
VertexLabels vertexLabels(const master::TriMesh& mesh, const std::vector<std::int32_t>& faceLabel);
struct LevellingStats {
    size_t seamPairs = 0;
    double before = 0, after = 0; // mean |log colour difference| over the seam pairs
};
LevellingStats levelColours(const master::TriMesh& mesh, const std::vector<PhotoView>& views, const std::vector<ViewMaps>& maps,
                            const std::vector<glm::vec3>& viewGain, const ProjectSettings& settings, VertexLabels& labels);

// feather.cpp: per vertex, the labels whose region lies within the strip half-width w, with the signed
// distance to that region's boundary (< 0 inside) and the gain to use there.
struct FeatherEntry {
    std::int32_t label = -1;
    float s = 0;
    glm::vec3 gain{0};
};
struct Feather {
    float w = 0;
    std::vector<std::uint32_t> offset; // CSR over vertices
    std::vector<FeatherEntry> entries;
};
Feather buildFeather(const master::TriMesh& mesh, const VertexLabels& labels, float w);

// shading.cpp: the capture lighting fitted to the vertices' projected colours (radiance, where valid);
// fills `irradiance` per vertex (relative, >= minIrradiance; 1 where nothing was estimated).
LightingEstimate estimateLighting(const master::TriMesh& mesh, const std::vector<glm::vec3>& radiance, const std::vector<std::uint8_t>& valid,
                                  const bake::MasterRays& rays, const ProjectSettings& settings, std::vector<float>& irradiance);

} // namespace vitrine::pipeline::texture::detail
