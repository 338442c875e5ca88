// Scan readers bounded by what they were given: tiny hostile files written here. Each read fails with a message naming the file and the problem,
// before anything of the claimed size is allocated.
#include "vitrine/mesh_readers.h"

#include "testsupport.h"

#include <gtest/gtest.h>

#include <cstring>

using namespace vitrine;
namespace fs = std::filesystem;

namespace {

using test::contains;

const std::string kPlyHead = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";

} // namespace

// ply_reader.cpp bounded ascii counts only by the file size (one item per byte): a file of S bytes could
// make it allocate 48 S bytes of vertex arrays. Each ascii value takes a character and a separator, so
// 20000 vertices of 11 properties need 440000 characters; 30000 newlines are refused before allocating.
TEST(ReaderLimits, asciiPlyCountsMustFitTheCharactersThatFollow) {
    const fs::path dir = test::scratchDir("limits_ply_ascii");
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 20000\n"
                             "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
                             "property float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                             "property float u\nproperty float v\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    test::writeText(dir / "claims.ply", head + std::string(30000, '\n'));
    auto r = readPly(dir / "claims.ply");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), (dir / "claims.ply").string() +
                                          ": truncated ascii PLY: the header's element counts need at least 440002 characters of data "
                                          "but only 30000 follow the header"))
        << r.message();
}

// A float index of 1e30 was cast to long long for the message (undefined behaviour); it is now printed.
TEST(ReaderLimits, plyFloatVertexIndexOutOfRangeIsReportedWithoutACast) {
    const fs::path dir = test::scratchDir("limits_ply_index");
    test::writeText(dir / "f.ply", kPlyHead + "element face 1\nproperty list uchar float vertex_indices\nend_header\n"
                                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 1e30\n");
    auto r = readPly(dir / "f.ply");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), "f.ply: face 0: vertex index 1e+30 is out of range (3 vertices)")) << r.message();
}

// Binary: a list's claimed length is checked against the bytes that are left (here 255 ints, 4 left).
TEST(ReaderLimits, binaryPlyListLongerThanTheFileIsRefused) {
    const fs::path dir = test::scratchDir("limits_ply_list");
    std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    std::vector<unsigned char> b(h.begin(), h.end());
    b.resize(b.size() + 36, 0);
    b.push_back(255);
    b.resize(b.size() + 4, 0);
    test::writeBytes(dir / "l.ply", b);
    auto r = readPly(dir / "l.ply");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), "l.ply: element 'face' 0: truncated: a list of 255 entries runs past the end of the file (4 bytes left)"))
        << r.message();
}

// Binary STL: 84 bytes claiming 200 million triangles (10 GB) are refused from the file size.
TEST(ReaderLimits, binaryStlClaimingMoreTrianglesThanItHoldsIsRefused) {
    const fs::path dir = test::scratchDir("limits_stl");
    std::vector<unsigned char> b(84, 0);
    const std::uint32_t count = 200'000'000;
    std::memcpy(b.data() + 80, &count, 4);
    test::writeBytes(dir / "claims.stl", b);
    auto r = readStl(dir / "claims.stl");
    ASSERT_FALSE(r.ok());
    EXPECT_TRUE(contains(r.message(), "claims.stl: truncated binary STL: header says 200000000 triangles (10000000084 bytes) but the file has 84 bytes"))
        << r.message();
}

