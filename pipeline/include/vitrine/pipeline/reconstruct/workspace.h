#pragma once
// COLMAP's files, read and written as plain structs: the text model (cameras.txt, images.txt,
// points3D.txt; https://colmap.github.io/format.html), the dense workspace's depth and normal maps
// (`W&H&C&` then little-endian float32, channel-planar: index c*W*H + row*W + col; COLMAP
// src/mvs/mat.h), fusion.cfg, and the point cloud stereo_fusion writes (fused.ply). Every reader is an
// untrusted-input reader: sizes are bounded before anything is allocated, every number is checked, and an
// error names the file and the line.
#include "vitrine/result.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vitrine::pipeline::reconstruct {

// One camera model of cameras.txt. Parameters in COLMAP's order for the model (src/base/camera_models.h):
// SIMPLE_PINHOLE f cx cy; PINHOLE fx fy cx cy; SIMPLE_RADIAL f cx cy k; RADIAL f cx cy k1 k2;
// OPENCV fx fy cx cy k1 k2 p1 p2. Pixel coordinates: (0,0) is the top-left corner of the top-left pixel.
struct CameraModel {
    std::uint32_t id = 0;
    std::string model;
    int width = 0, height = 0;
    std::vector<double> params;
    double fx() const;
    double fy() const;
    double cx() const;
    double cy() const;
};

struct Observation {
    glm::dvec2 xy{0.0};          // pixels
    std::int64_t point3D = -1;   // -1: not triangulated
};

// A registered image: world-to-camera rotation and translation, x_cam = R x_world + t (camera looks
// along +z, y down). COLMAP stores the rotation as a unit quaternion (qw, qx, qy, qz).
struct ModelImage {
    std::uint32_t id = 0;
    std::uint32_t cameraId = 0;
    std::string name;
    glm::dvec4 q{1, 0, 0, 0}; // qw qx qy qz
    glm::dmat3 R{1.0};
    glm::dvec3 t{0.0};
    std::vector<Observation> points2D;
    glm::dvec3 centre() const { return -glm::transpose(R) * t; } // camera centre in world coordinates
};

struct TrackElement {
    std::uint32_t imageId = 0;
    std::uint32_t point2DIdx = 0;
};

struct ModelPoint {
    std::uint64_t id = 0;
    glm::dvec3 xyz{0.0};
    std::array<std::uint8_t, 3> rgb{0, 0, 0};
    double error = 0.0; // mean reprojection error, pixels
    std::vector<TrackElement> track;
};

struct SparseModel {
    std::vector<CameraModel> cameras;
    std::vector<ModelImage> images;
    std::vector<ModelPoint> points;
    const CameraModel* camera(std::uint32_t id) const;
    const ModelImage* image(std::uint32_t id) const;
    const ModelImage* imageNamed(const std::string& name) const;
    double meanReprojectionError() const; // mean of the points' errors, px (0 without points)
    double meanTrackLength() const;       // mean observations per point (0 without points)
};

struct ModelReadLimits {
    size_t maxFileBytes = size_t(2) << 30;
    size_t maxCameras = 100000;
    size_t maxImages = 100000;
    size_t maxPoints = size_t(50) << 20;
    size_t maxObservationsPerImage = 1000000;
    size_t maxTrackLength = 100000;
};

// Reads DIR/cameras.txt, DIR/images.txt and DIR/points3D.txt (colmap model_converter --output_type TXT)
// and checks them against each other: every image's camera exists, every track names an existing image
// and observation, and every observation that names a point is on that point's track.
Result<SparseModel> readTextModel(const std::filesystem::path& dir, const ModelReadLimits& limits = {});
// Writes the three text files (each written atomically), %.17g so that a model read back is the same.
// The rotation written is `q` (normalised); R is not consulted.
Result<void> writeTextModel(const std::filesystem::path& dir, const SparseModel& model);

glm::dmat3 rotationFromQuaternion(const glm::dvec4& q); // (qw, qx, qy, qz), normalised first
glm::dvec4 quaternionFromRotation(const glm::dmat3& R); // qw >= 0

// A dense map: a depth map (channels 1, camera-frame z, <= 0 invalid) or a normal map (channels 3, unit,
// camera frame, facing the camera). Channel-planar storage, as in the file.
// Sampling: COLMAP's dense stage back-projects map pixel (col, row) through inv(K) (col, row, 1)
// (src/mvs/fusion.cc, and patch_match_cuda.cu's ComputePointAtDepth), i.e. at the integer image
// coordinate, half a pixel off the sparse model's convention where a pixel's centre is (col + 0.5,
// row + 0.5). A map meant for stereo_fusion must be sampled the same way; measured: maps sampled at the
// pixel centres fuse 0.22 mm off the true surface on the 480x360 test set instead of 0.0x mm
// (tests/reconstruct/fusion_truth_test.cpp).
struct DenseMap {
    int width = 0, height = 0, channels = 0;
    std::vector<float> data; // c*W*H + row*W + col
    float at(int col, int row, int c = 0) const { return data[(size_t(c) * size_t(height) + size_t(row)) * size_t(width) + size_t(col)]; }
    float& at(int col, int row, int c = 0) { return data[(size_t(c) * size_t(height) + size_t(row)) * size_t(width) + size_t(col)]; }
};

inline constexpr int kMaxMapSide = 16384;
// Reads a COLMAP map file. Errors: a malformed header, sides outside [1, kMaxMapSide], channels other than
// 1..4, a size that does not match W*H*C floats, non-finite values.
Result<DenseMap> readDenseMap(const std::filesystem::path& path);
// Writes a map file atomically. Errors: empty map, data size not W*H*C, non-finite values.
Result<void> writeDenseMap(const std::filesystem::path& path, const DenseMap& map);

// The dense workspace image_undistorter writes: images/, sparse/, stereo/{depth_maps,normal_maps,
// consistency_graphs}, stereo/fusion.cfg and stereo/patch-match.cfg. `kind` is "geometric" or
// "photometric" (stereo_fusion's --input_type).
std::filesystem::path depthMapPath(const std::filesystem::path& workspace, const std::string& image, const std::string& kind = "geometric");
std::filesystem::path normalMapPath(const std::filesystem::path& workspace, const std::string& image, const std::string& kind = "geometric");

// stereo/fusion.cfg: the names of the images whose maps stereo_fusion fuses, one per line.
Result<std::vector<std::string>> readFusionConfig(const std::filesystem::path& path);
Result<void> writeFusionConfig(const std::filesystem::path& path, const std::vector<std::string>& images);

// The point cloud of `colmap stereo_fusion` (binary little-endian PLY: float x y z nx ny nz, uchar red
// green blue). Errors: another format, missing x/y/z, truncated data, non-finite values.
struct FusedPoint {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f};
    std::array<std::uint8_t, 3> rgb{0, 0, 0};
};
Result<std::vector<FusedPoint>> readFusedPly(const std::filesystem::path& path, size_t maxPoints = size_t(100) << 20);

} // namespace vitrine::pipeline::reconstruct
