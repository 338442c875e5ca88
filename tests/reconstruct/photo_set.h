#pragma once
// Generated photo sets for the photogrammetry tests (reconstruct, MVS, texturing): a richly textured
// bumpy object of about 150 mm on a speckled turntable disc, rendered headless by Vitrine's own renderer
// (lavapipe in CI) from cameras on rings around it with known intrinsics and poses, then degraded like
// a phone photo (vignetting, a tone curve, sensor noise, JPEG). The true surface is kept as a mesh, so a
// test can ray-cast the true depth and normal of any pixel (Embree) and measure distances in mm.
//
// Conventions are COLMAP's (https://colmap.github.io/format.html): a camera looks along +z with y down,
// x_cam = R x_world + t, pixel (0,0) is the top-left corner of the top-left pixel. World units: mm,
// +Y up, the object centred at the origin.
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/pipeline/reconstruct/workspace.h"
#include "vitrine/pipeline/texture/projective.h"
#include "vitrine/result.h"

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace vitrine::test {

struct PhotoSetSpec {
    int width = 800, height = 600;
    double yfovDeg = 40.0;                 // vertical field of view
    std::vector<double> ringElevationsDeg{15.0, 40.0};
    int photosPerRing = 12;                // rings are offset by half a step in azimuth
    double distanceMm = 400.0;             // camera centre to the look-at point
    double objectRadiusMm = 75.0;          // mean radius of the bumpy object (about 150 mm across)
    unsigned seed = 1;                     // textures, bumps and noise
    double vignetting = 0.35;              // relative fall-off in the corners
    double noiseSigma = 0.006;             // read noise (linear), plus shot noise 0.01 * sqrt(value)
    int jpegQuality = 92;
    // ArUco markers printed on the turntable (none when markerSizeMm is 0): markerCount markers with ids
    // 0, 1, ... of OpenCV's dictionary markerDictionary (cv::aruco::PREDEFINED_DICTIONARY_NAME; 0 is
    // DICT_4X4_50), markerSizeMm the black square's side, their centres on a circle of markerRingRadiusMm
    // around the turntable's centre, all printed upright as on one sheet: each marker's top edge (corner 0
    // to corner 1) along world +X, its left edge (corner 0 to corner 3) along +Z, with a white margin of
    // one cell. With markers the turntable's texture has 2048 texels a side instead of 1024 (the same
    // speckle sizes in mm), and the disc's radius is tableRadiusScale x objectRadiusMm.
    double markerSizeMm = 0;
    int markerCount = 8;
    double markerRingRadiusMm = 135.0;
    int markerDictionary = 0;
    double tableRadiusScale = 2.3;
    // For the texturing tests: unlit materials that emit their texture (a photo then shows the albedo
    // itself, whatever the angle), each photo's exposure multiplied by a gain drawn uniformly from
    // [1 - gainJitter, 1 + gainJitter] (the photos' differing exposures that colour levelling removes), and
    // the plain sRGB encoding instead of the phone-like tone curve.
    // textureFeatureScale > 1 makes the object's disks that many times larger (and fewer), for tests that
    // need a texture the photos resolve.
    bool unlit = false;
    double textureFeatureScale = 1.0;
    double specular = 0.3;           // KHR_materials_specular factor of both materials (0: diffuse only)
    double objectRoughness = 0.8;
    double gainJitter = 0;
    bool toneCurve = true;
    // A ColorChecker Classic printed flat on the turntable when chartLabD50 holds its 24 patches (CIELAB
    // under D50, X-Rite's order, row-major from dark skin): 6 x 4 square patches of chartPatchMm with
    // gaps of a fifth of that on a black frame, centred at chartCentreXZ (world x, z in mm) with its rows
    // along +X. Each patch's albedo is its reference colour in linear sRGB (Bradford D50 -> D65), clipped
    // to [0, 1], stored as 8-bit sRGB like the rest of the texture. Its place must be clear of the object
    // and the markers.
    std::vector<glm::dvec3> chartLabD50;
    double chartPatchMm = 9.0;
    glm::dvec2 chartCentreXZ{-110.0, 60.0};
};

// A patch of the printed chart: its centre on the turntable (world mm) and its albedo (linear sRGB) as
// printed, after the 8-bit encoding.
struct TrueChartPatch {
    glm::dvec3 centre{0.0};
    glm::dvec3 albedo{0.0};
};

// A marker on the turntable: its four corners in world mm, in ArUco's order (top-left, top-right,
// bottom-right, bottom-left as printed).
struct TrueMarker {
    int id = -1;
    std::array<glm::dvec3, 4> corners{};
};

// A camera of the set, in COLMAP's conventions (PINHOLE: no distortion).
struct TruthCamera {
    std::string name;  // the photo's file name
    glm::dmat3 R{1.0};
    glm::dvec3 t{0.0};
    double fx = 0, fy = 0, cx = 0, cy = 0;
    int width = 0, height = 0;
    glm::dvec3 centre() const { return -glm::transpose(R) * t; }
};

// Ray casts against the set's true surface (object and disc), thread-safe.
class TruthSurface {
public:
    virtual ~TruthSurface() = default;
    // Distance along the unit direction to the first hit (< 0: none), and the unit geometric normal there.
    virtual double cast(const glm::dvec3& origin, const glm::dvec3& dir, glm::dvec3* normal) const = 0;
};

// Embree 3 over `mesh` (ROBUST traversal, so a ray through a shared edge does not slip through); null when
// Embree fails.
std::shared_ptr<const TruthSurface> makeTruthSurface(const pipeline::master::TriMesh& mesh);

struct PhotoSet {
    std::vector<std::filesystem::path> photos;
    std::vector<TruthCamera> cameras;          // one per photo, same order
    pipeline::master::TriMesh object;          // the textured object alone (mm)
    pipeline::master::TriMesh surface;         // object + turntable disc (mm): what the cameras see
    double objectSizeMm = 0;                   // the object's bounding-box diagonal
    double tableHeightMm = 0;                  // world y of the turntable's top (the marker plane)
    std::vector<TrueMarker> markers;           // empty unless the spec asked for markers
    std::vector<TrueChartPatch> chart;         // empty unless the spec asked for a chart
    std::shared_ptr<const TruthSurface> rays;  // over `surface`
    // The true albedo (sRGB-encoded RGBA8 textures) and uv0 per vertex of `surface` (the object's vertices
    // first, then the disc's): surfaceTexture[i] is the texture of the vertices from textureStart[i] on.
    std::vector<glm::vec2> surfaceUv;
    std::vector<ImageData> surfaceTexture;
    std::vector<std::uint32_t> textureStart;
    std::vector<double> gains;                 // each photo's exposure gain (1 without gainJitter)
};

// The set's photos with their true cameras, for the texturing (texture::PhotoView), each linear value
// multiplied by linearScale (1: the pixels as written). Errors: a photo that cannot be read.
Result<std::vector<pipeline::texture::PhotoView>> photoViews(const PhotoSet& set, double linearScale = 1.0);

// The true linear albedo at barycentrics (u, v) of face `face` of set.surface (bilinear, wrapping in x).
glm::vec3 trueAlbedo(const PhotoSet& set, std::uint32_t face, float u, float v);

// Renders the set into `dir` (photo_000.jpg, ...). Errors: no Vulkan device, a validation message, a
// write failure.
Result<PhotoSet> makePhotoSet(const std::filesystem::path& dir, const PhotoSetSpec& spec = {});

// How many of the set's cameras see the true-surface point X (mm): it lies in front of the camera, projects
// inside the image, and the ray from the camera's centre reaches it first (within 0.05 mm).
int camerasSeeing(const PhotoSet& set, const glm::dvec3& X);

// The true depth (camera-frame z, 0 where the ray hits nothing) and normal (camera frame, facing the
// camera) of every map pixel of `camera`, in COLMAP's dense-map layout and sampling: map pixel (col, row)
// holds the surface along the ray through image coordinate (col, row), not (col + 0.5, row + 0.5)
// (workspace.h, DenseMap).
struct TrueMaps {
    pipeline::reconstruct::DenseMap depth, normal;
    double coverage = 0; // fraction of pixels with a surface
};
TrueMaps trueMaps(const PhotoSet& set, const TruthCamera& camera);

// A COLMAP dense workspace built from the truth, as image_undistorter lays it out: images/ (the
// photos), sparse/ (text model: one PINHOLE camera, the true poses, and sparse points sampled on the true
// surface with their tracks, which stereo_fusion needs for its view graph), stereo/{depth_maps,
// normal_maps} (empty unless writeTrueMaps), stereo/fusion.cfg and stereo/patch-match.cfg.
Result<void> writeTruthWorkspace(const PhotoSet& set, const std::filesystem::path& workspace, bool writeTrueMaps);

} // namespace vitrine::test
