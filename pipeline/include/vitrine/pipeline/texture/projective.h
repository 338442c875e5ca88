#pragma once
// Colour from the photographs (docs/texture.md): the undistorted, colour-corrected photos of a
// reconstruction, projected onto the master, so that the diffuse maps and the master's vertex colours carry
// the artefact's measured colours rather than a blend of vertex colours. After Waechter, Moehrle and
// Goesele 2014, "Let There Be Color! Large-Scale Texturing of 3D Reconstructions" (ECCV):
//   1. per photo, a depth map of the master by ray casting (Embree), the distance of every pixel to a depth
//      discontinuity, and a sharpness image (gradient magnitude);
//   2. per master face and photo that sees it: the quality (projected footprint in pixels, viewing angle,
//      distance to a depth discontinuity, sharpness) and the face's mean colour; photos whose colour of a
//      face departs from the median of all the photos that see it (after each photo's overall gain) are
//      rejected for that face (highlights, moving shadows, occluders);
//   3. view selection: one photo per face, a Potts MRF over the face graph solved by min-sum loopy belief
//      propagation, so that each region comes from one sharp photo rather than a ghosted blend;
//   4. global colour levelling: per vertex and photo, a gain (an offset in log colour), a sparse
//      least-squares solve (Eigen) that makes the two sides of every seam agree while keeping the gains
//      smooth inside each region;
//   5. per point: the selected photo, levelled, feathered across a strip along each seam with the photo of
//      the other side, and checked against the median of the best photos that see the point.
// Units: mm; cameras in COLMAP's conventions (x_cam = R x_world + t, +z forward, y down, pixel (0,0) the
// top-left corner of the top-left pixel); colours linear.
#include "vitrine/pipeline/bake/bake.h"
#include "vitrine/pipeline/master/scale_align.h"
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/pipeline/progress.h"
#include "vitrine/result.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace vitrine::pipeline::texture {

// One photograph with its pinhole camera (an undistorted image), its pixels as 8-bit sRGB-encoded RGB
// (decoded exactly, IEC 61966-2-1, when sampled): photos are 8-bit JPEGs or are stored as such.
struct PhotoView {
    std::string name;
    int width = 0, height = 0;
    double fx = 0, fy = 0, cx = 0, cy = 0;
    glm::dmat3 R{1.0};
    glm::dvec3 t{0.0};
    std::vector<std::uint8_t> srgb; // width * height * 3, row-major from the top
    glm::dvec3 centre() const { return -glm::transpose(R) * t; }
};

// The views of a reconstruction's dense workspace: DIR/sparse (COLMAP text model, PINHOLE or
// SIMPLE_PINHOLE cameras) and DIR/images/NAME, with `toMaster` applied to the poses (the master stage's
// scale and alignment, ScaleReport::total), so that the cameras look at the master. Images in a linear
// encoding (OpenImageIO's colour space "linear", e.g. `vitrine color apply --linear` TIFFs) are converted
// to sRGB. Errors name the file: no sparse model, a camera model with distortion, an image missing,
// unreadable or of a size other than its camera's.
Result<std::vector<PhotoView>> loadWorkspaceViews(const std::filesystem::path& workspace,
                                                  const master::Similarity& toMaster = {});

struct ProjectSettings {
    // Photos by file name that take no part (held out for the evidence: report's held-out comparison).
    std::vector<std::string> exclude;
    int depthDownscale = 2;        // the visibility depth maps at 1/N of each photo's resolution
    double discontinuityPx = 8.0;  // quality ramps from 0.05 at a depth discontinuity to 1 at this distance (photo px)
    int maxCandidates = 12;        // the best photos per face kept as labels
    double smoothness = 0.6;       // Potts penalty between neighbouring faces of different photos (data cost in [0, 1])
    int bpIterations = 30;
    bool level = true;             // global colour levelling
    double levelSmoothness = 1.0;  // weight of the gains' smoothness inside a region against the seams' agreement
    double featherMm = 0;          // strip half-width along the seams; 0: 3 x the master's mean edge, at least 0.5 % of its diagonal
    double outlierLog = 0.35;      // rejection: |log colour - log median| above this in any channel (a factor of 1.42)
    int robustViews = 5;           // photos per point for the per-point median check
    // Albedo, not a photo of the lighting (docs/texture.md, "Shading"): the capture's irradiance is
    // estimated as an ambient term times the ambient occlusion plus one directional key light with its
    // cast shadows, fitted to the projected colours of the master's vertices, and divided out. The scale:
    // a surface facing the key light, unoccluded, keeps its colour (the colour chart's calibration is taken
    // with the chart facing the light). False for scenes without shading (emissive test scenes).
    bool removeShading = true;
    int occlusionRays = 32;        // per vertex, cosine-weighted, over the whole master
    double keyConeDeg = 40.0;      // the refinement searches a quarter of this cone around the sphere search's best direction
    int keyDirections = 48;        // directions of the refinement (the sphere search takes four times as many)
    double minIrradiance = 0.1;    // relative; below it (deep shadow) the division is capped
    size_t fitVertices = 60000;    // master edges (an even subset) the lighting is fitted on
};

// The capture lighting found by the shading removal.
struct LightingEstimate {
    bool estimated = false;
    glm::dvec3 keyDirection{0.0};  // unit, from the surface towards the key light (world frame)
    double ambient = 0, key = 0;   // E = ambient * (1 - g + g * occlusion) + key * max(0, n.l) * shadow, ambient + key = 1
    double occlusionShare = 1;     // g: how much of the ambient light the object's own occlusion blocks
    double residual = 0;           // mean |difference of log luminance - difference of log E| along the fitted edges
    double residualWithoutKey = 0; // the same with the ambient term alone (how much the key light explains)
    double shadowedFraction = 0;   // fitted vertices the key light does not reach
    size_t vertices = 0;           // vertices of the fitted edges
};

struct ProjectReport {
    size_t views = 0;              // photos used
    size_t faces = 0, facesSeen = 0; // master faces, and those at least one photo sees
    size_t labelsUsed = 0;         // photos that colour at least one face
    size_t rejected = 0;           // (face, photo) pairs rejected by the photo-consistency check
    size_t seamEdges = 0;          // master edges between faces of different photos
    double seamLogBefore = 0, seamLogAfter = 0; // mean |log colour| difference across the seams, before and after levelling
    double secondsVisibility = 0, secondsSelection = 0, secondsLevelling = 0, secondsShading = 0, secondsTotal = 0;
    LightingEstimate lighting;
};

// The projection, ready to colour any point of the master: the bake's diffuse source (BakeSettings::colour).
// at() returns the albedo (the shading divided out, when removeShading) in linear RGB.
class ProjectedColour : public bake::SurfaceColour {
  public:
    // The photos' colour at the point before the shading is divided out: what a photo from a new camera
    // would show under the capture lighting (the held-out evidence compares it with such photos).
    virtual std::optional<glm::vec3> radianceAt(std::uint32_t face, float u, float v, const glm::dvec3& p) const = 0;
    // The estimated capture irradiance at the point, relative (1: facing the key light, unoccluded).
    virtual float irradianceAt(std::uint32_t face, float u, float v) const = 0;
    virtual const ProjectReport& report() const = 0;
    // The photo colouring each master face (index into the views), -1 where none sees it.
    virtual const std::vector<std::int32_t>& faceLabels() const = 0;
    // The master's vertex colours from the same projection (linear RGBA, alpha 1); a vertex no photo sees
    // keeps `fallback`'s colour when it has one, else mid grey.
    virtual std::vector<glm::vec4> vertexColours(const std::vector<glm::vec4>& fallback) const = 0;
};

// Errors: no views, a master without faces, views with bad intrinsics or image sizes, no view seeing any
// face ("the cameras do not look at the model: check that the photos belong to this scan").
Result<std::shared_ptr<const ProjectedColour>> projectPhotos(const master::TriMesh& master, std::vector<PhotoView> views,
                                                             const ProjectSettings& settings = {},
                                                             const ProgressFn& progress = {});

} // namespace vitrine::pipeline::texture
