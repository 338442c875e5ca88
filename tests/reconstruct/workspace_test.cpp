// COLMAP's files through our readers and writers: the text model round-trips through COLMAP itself
// (model_converter TXT -> BIN -> TXT), the map files keep every float, and malformed files are refused
// with a message naming the file, the line and the problem.
#include "testsupport.h"

#include "vitrine/pipeline/reconstruct/colmap_driver.h"
#include "vitrine/pipeline/reconstruct/workspace.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace vitrine::test {
namespace {

namespace rc = pipeline::reconstruct;
namespace fs = std::filesystem;

// Two images seeing two points; rotations from unit quaternions.
rc::SparseModel smallModel() {
    rc::SparseModel m;
    m.cameras.push_back({1, "SIMPLE_RADIAL", 800, 600, {812.5, 400.25, 299.75, -0.0123}});
    for (std::uint32_t i = 1; i <= 2; ++i) {
        rc::ModelImage im;
        im.id = i * 10;
        im.cameraId = 1;
        im.name = "photo_" + std::to_string(i) + ".jpg";
        im.q = glm::normalize(glm::dvec4(0.9, 0.1 * i, -0.2, 0.3));
        im.R = rc::rotationFromQuaternion(im.q);
        im.t = {1.5 * i, -2.25, 400.125};
        im.points2D = {{{10.5, 20.25}, 7}, {{30.125, 40.0}, -1}, {{50.0, 60.5}, 9}};
        m.images.push_back(im);
    }
    m.points.push_back({7, {1.0, 2.0, 3.0}, {255, 0, 12}, 0.5, {{10, 0}, {20, 0}}});
    m.points.push_back({9, {-1.0, 0.25, 1e-3}, {1, 2, 3}, 0.25, {{10, 2}, {20, 2}}});
    return m;
}

void expectSameModel(const rc::SparseModel& a, const rc::SparseModel& b, double tol) {
    ASSERT_EQ(a.cameras.size(), b.cameras.size());
    ASSERT_EQ(a.images.size(), b.images.size());
    ASSERT_EQ(a.points.size(), b.points.size());
    EXPECT_EQ(a.cameras[0].model, b.cameras[0].model);
    for (size_t k = 0; k < a.cameras[0].params.size(); ++k) EXPECT_NEAR(a.cameras[0].params[k], b.cameras[0].params[k], tol);
    for (const auto& im : a.images) {
        const rc::ModelImage* o = b.imageNamed(im.name);
        ASSERT_NE(o, nullptr) << im.name;
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(im.t[k], o->t[k], tol);
        for (int c = 0; c < 3; ++c)
            for (int r = 0; r < 3; ++r) EXPECT_NEAR(im.R[c][r], o->R[c][r], tol);
        ASSERT_EQ(im.points2D.size(), o->points2D.size());
        for (size_t k = 0; k < im.points2D.size(); ++k) EXPECT_EQ(im.points2D[k].point3D, o->points2D[k].point3D);
    }
    EXPECT_NEAR(a.meanTrackLength(), b.meanTrackLength(), 1e-12);
    EXPECT_NEAR(a.meanReprojectionError(), b.meanReprojectionError(), tol);
}

TEST(Workspace, TextModelRoundTripsThroughColmap) {
    const auto dir = scratchDir("ws_roundtrip");
    const rc::SparseModel m = smallModel();
    ASSERT_TRUE(rc::writeTextModel(dir / "txt", m).ok());
    auto back = rc::readTextModel(dir / "txt");
    ASSERT_TRUE(back.ok()) << back.message();
    expectSameModel(m, *back, 1e-12);
    EXPECT_DOUBLE_EQ(back->meanTrackLength(), 2.0);
    EXPECT_DOUBLE_EQ(back->meanReprojectionError(), 0.375);
    // COLMAP reads our text, writes its binary, and its text from that reads back the same.
    fs::create_directories(dir / "bin");
    fs::create_directories(dir / "txt2");
    auto r1 = rc::runColmap({}, "model_converter", {"--input_path", (dir / "txt").string(), "--output_path", (dir / "bin").string(), "--output_type", "BIN"},
                            dir / "log.txt", 60);
    ASSERT_TRUE(r1.ok()) << r1.message();
    auto r2 = rc::runColmap({}, "model_converter", {"--input_path", (dir / "bin").string(), "--output_path", (dir / "txt2").string(), "--output_type", "TXT"},
                            dir / "log.txt", 60);
    ASSERT_TRUE(r2.ok()) << r2.message();
    auto colmapText = rc::readTextModel(dir / "txt2");
    ASSERT_TRUE(colmapText.ok()) << colmapText.message();
    expectSameModel(m, *colmapText, 1e-9);
}

TEST(Workspace, QuaternionAndRotationAgree) {
    for (const glm::dvec4 q : {glm::dvec4(1, 0, 0, 0), glm::dvec4(0, 1, 0, 0), glm::dvec4(0, 0, 0, 1), glm::dvec4(0.1, -0.7, 0.7, 0.1), glm::dvec4(0.5, 0.5, 0.5, 0.5)}) {
        const glm::dvec4 qn = glm::normalize(q);
        const glm::dmat3 R = rc::rotationFromQuaternion(qn);
        EXPECT_NEAR(glm::determinant(R), 1.0, 1e-12);
        const glm::dvec4 back = rc::quaternionFromRotation(R);
        const double d = std::min(glm::length(back - qn), glm::length(back + qn));
        EXPECT_LT(d, 1e-12) << qn.x << " " << qn.y << " " << qn.z << " " << qn.w;
    }
}

struct BadModel {
    const char* file;
    std::string text;
    const char* expect; // a part of the message
};

TEST(Workspace, MalformedTextModelsAreRefusedWithFileAndLine) {
    const auto dir = scratchDir("ws_bad");
    const rc::SparseModel m = smallModel();
    const std::vector<BadModel> cases{
        {"cameras.txt", "# c\n1 SIMPLE_RADIAL 800 600 812 400 300\n", "cameras.txt:2: SIMPLE_RADIAL has 4 parameters; the line has 3"},
        {"cameras.txt", "1 SIMPLE_RADIAL 800 600 nan 400 300 0\n", "cameras.txt:1: parameter 1 'nan' is not a finite number"},
        {"cameras.txt", "1 PINHOLE 800 -600 800 800 400 300\n", "cameras.txt:1: image size"},
        {"cameras.txt", "1 MYSTERY 800 600 1 2 3\n", "unknown camera model 'MYSTERY'"},
        {"images.txt", "10 2 0 0 0 1 2 3 1 a.jpg\n\n", "images.txt:1: the rotation quaternion is not of unit length"},
        {"images.txt", "10 1 0 0 0 1 2 3 1 a.jpg\n", "images.txt:1: image 10 has no POINTS2D line"},
        {"images.txt", "10 1 0 0 0 1 2 3 1 a.jpg\n1 2\n", "images.txt:2: POINTS2D must be triples"},
        {"images.txt", "10 1 0 0 0 1 2 3 5 a.jpg\n\n", "image a.jpg names camera 5, which cameras.txt does not have"},
        {"images.txt", "10 1 0 0 0 1 2 3 1 my photo.jpg\n\n", "images.txt:1: expected IMAGE_ID"},
        {"points3D.txt", "7 1 2 3 255 0 12 0.5 10 0 20 5\n", "point 7's track names 2D point 5 of image photo_2.jpg, which has 3"},
        {"points3D.txt", "7 1 2 3 255 0 12 0.5 10 0 99 0\n", "point 7's track names image 99"},
        {"points3D.txt", "7 1 2 3 256 0 12 0.5 10 0\n", "points3D.txt:1: colour values"},
        {"points3D.txt", "7 1 2 3 255 0 12 0.5 10 0 20 0\n", "image photo_1.jpg's 2D point 2 names point 9, which points3D.txt does not have"},
    };
    for (const auto& c : cases) {
        fs::remove_all(dir / "m");
        ASSERT_TRUE(rc::writeTextModel(dir / "m", m).ok());
        writeText(dir / "m" / c.file, c.text);
        auto r = rc::readTextModel(dir / "m");
        ASSERT_FALSE(r.ok()) << c.file << ": " << c.text;
        EXPECT_NE(r.message().find(c.expect), std::string::npos) << "message: " << r.message() << "\nexpected: " << c.expect;
        EXPECT_NE(r.message().find((dir / "m").string()), std::string::npos) << "the message does not name the file: " << r.message();
    }
    fs::remove(dir / "m" / "points3D.txt");
    auto missing = rc::readTextModel(dir / "m");
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.message().find("points3D.txt: missing"), std::string::npos) << missing.message();
}

TEST(Workspace, DenseMapsKeepEveryFloatAndRefuseBadFiles) {
    const auto dir = scratchDir("ws_maps");
    rc::DenseMap n{7, 5, 3, {}};
    for (int i = 0; i < 7 * 5 * 3; ++i) n.data.push_back(float(i) * 0.125f - 3.0f);
    ASSERT_TRUE(rc::writeDenseMap(dir / "n.bin", n).ok());
    // COLMAP's layout: the header, then channel-planar floats.
    const std::string bytes = readText(dir / "n.bin");
    ASSERT_EQ(bytes.substr(0, 6), "7&5&3&");
    ASSERT_EQ(bytes.size(), 6 + 7 * 5 * 3 * 4u);
    float v;
    std::memcpy(&v, bytes.data() + 6 + 4 * (1 * 35 + 2 * 7 + 4), 4); // channel 1, row 2, column 4
    EXPECT_EQ(v, n.at(4, 2, 1));
    auto back = rc::readDenseMap(dir / "n.bin");
    ASSERT_TRUE(back.ok()) << back.message();
    EXPECT_EQ(back->data, n.data);

    writeText(dir / "short.bin", "7&5&1&" + std::string(10, '\0'));
    auto s = rc::readDenseMap(dir / "short.bin");
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("needs 140 bytes of data after the header; the file has 10"), std::string::npos) << s.message();
    writeText(dir / "hdr.bin", "abc");
    auto h = rc::readDenseMap(dir / "hdr.bin");
    ASSERT_FALSE(h.ok());
    EXPECT_NE(h.message().find("expected a header WIDTH&HEIGHT&CHANNELS&"), std::string::npos) << h.message();
    writeText(dir / "huge.bin", "100000&100000&1&");
    auto g = rc::readDenseMap(dir / "huge.bin");
    ASSERT_FALSE(g.ok());
    EXPECT_NE(g.message().find("outside 1..16384"), std::string::npos) << g.message();
    rc::DenseMap bad{2, 1, 1, {1.0f, std::numeric_limits<float>::quiet_NaN()}};
    EXPECT_FALSE(rc::writeDenseMap(dir / "nan.bin", bad).ok());
    std::string nan = "2&1&1&";
    const float vals[2] = {1.0f, std::numeric_limits<float>::infinity()};
    nan.append(reinterpret_cast<const char*>(vals), 8);
    writeText(dir / "inf.bin", nan);
    auto i = rc::readDenseMap(dir / "inf.bin");
    ASSERT_FALSE(i.ok());
    EXPECT_NE(i.message().find("column 1, row 0, channel 0 is not finite"), std::string::npos) << i.message();
}

TEST(Workspace, FusionConfigAndFusedPly) {
    const auto dir = scratchDir("ws_cfg");
    ASSERT_TRUE(rc::writeFusionConfig(dir / "fusion.cfg", {"a.jpg", "sub/b.jpg"}).ok());
    auto names = rc::readFusionConfig(dir / "fusion.cfg");
    ASSERT_TRUE(names.ok()) << names.message();
    EXPECT_EQ(*names, (std::vector<std::string>{"a.jpg", "sub/b.jpg"}));
    // A PLY as stereo_fusion writes it, one vertex, then a truncated one.
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                      "property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
    const float f[6] = {1.5f, -2.0f, 3.25f, 0.0f, 0.0f, 1.0f};
    std::string good = ply;
    good.append(reinterpret_cast<const char*>(f), 24);
    good += "\x0a\x14\x1e";
    writeText(dir / "fused.ply", good);
    auto pts = rc::readFusedPly(dir / "fused.ply");
    ASSERT_TRUE(pts.ok()) << pts.message();
    ASSERT_EQ(pts->size(), 1u);
    EXPECT_EQ((*pts)[0].position, glm::vec3(1.5f, -2.0f, 3.25f));
    EXPECT_EQ((*pts)[0].rgb[2], 30);
    writeText(dir / "cut.ply", good.substr(0, good.size() - 5));
    auto cut = rc::readFusedPly(dir / "cut.ply");
    ASSERT_FALSE(cut.ok());
    EXPECT_NE(cut.message().find("truncated"), std::string::npos) << cut.message();
}

} // namespace
} // namespace vitrine::test
