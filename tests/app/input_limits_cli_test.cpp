// Hostile command-line values and input files as a user passes them: every one must end with exit 2
// and a message naming the option or the file and the problem, quickly, never with exit 3 ("internal
// error") or an exhausted machine. The inputs are generated here, a few hundred bytes each.
#include "testsupport.h"

#include <gtest/gtest.h>

#include <chrono>

using namespace vitrine;
namespace fs = std::filesystem;

namespace {

struct CliRun {
    int code = -1;
    std::string output;
    double seconds = 0;
};

CliRun runVitrine(const std::string& args) {
    CliRun r;
    const auto t0 = std::chrono::steady_clock::now();
    r.code = test::runCommand(test::vitrineBinary().string() + " " + args, &r.output);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

// A closed axis-aligned cube of side `mm` as ASCII STL: 12 facets, surface 6 mm^2 per mm^2 of side.
std::string cubeStl(double mm) {
    const double v[8][3] = {{0, 0, 0}, {mm, 0, 0}, {mm, mm, 0}, {0, mm, 0}, {0, 0, mm}, {mm, 0, mm}, {mm, mm, mm}, {0, mm, mm}};
    const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                          {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
    std::string s = "solid cube\n";
    for (const auto& t : f) {
        s += " facet normal 0 0 0\n  outer loop\n";
        for (int k : t)
            s += "   vertex " + std::to_string(v[k][0]) + " " + std::to_string(v[k][1]) + " " + std::to_string(v[k][2]) + "\n";
        s += "  endloop\n endfacet\n";
    }
    return s + "endsolid cube\n";
}

fs::path writeCube(const std::string& dirName) {
    const fs::path dir = test::scratchDir(dirName);
    test::writeText(dir / "cube.stl", cubeStl(10));
    return dir;
}

} // namespace

// app/master_args.cpp: "--iterations 1e20" and "--max-hole-edges 1e30" were cast double -> int/size_t
// (undefined behaviour); they are now refused with the allowed range.
TEST(InputLimitsCli, masterRefusesIntegerOptionsOutOfRange) {
    const fs::path dir = writeCube("limits_master_args");
    const std::string scan = (dir / "cube.stl").string(), out = " --out " + (dir / "m").string();
    struct Case {
        const char* args;
        const char* message;
    } cases[] = {
        {"--iterations 1e20", "--iterations: 1e20 is outside [0, 100]"},
        {"--iterations 101", "--iterations: 101 is outside [0, 100]"},
        {"--iterations 2.5", "--iterations: '2.5' is not an integer"},
        {"--max-hole-edges 1e30", "--max-hole-edges: 1e30 is outside [0, 10000000]"},
        {"--max-hole-edges -1", "--max-hole-edges: -1 is outside [0, 10000000]"},
        {"--feature-angle 1e300", "--feature-angle: 1e300 is outside [0, 180]"},
        {"--floater-fraction 2", "--floater-fraction: 2 is outside [0, 1]"},
        {"--edge 0", "--edge must be > 0 mm"},
        {"--edge nan", "--edge: 'nan' is not a finite number"},
    };
    for (const auto& c : cases) {
        const CliRun r = runVitrine("master " + scan + out + " " + c.args);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << " printed:\n" << r.output;
        EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
    }
    EXPECT_FALSE(fs::exists(dir / "m" / "master.glb"));
}

// `--edge 1e-9` made every split pass quadruple the faces until memory ran out. The remesher now
// estimates the face count from the scan's area (600 mm^2 for the 10 mm cube) and refuses it, saying
// the count: at 1e-3 mm that is 600 / (sqrt(3)/4 (4/3 1e-3)^2) = 7.8e8 faces, over 5e7.
TEST(InputLimitsCli, masterRefusesAnEdgeThatWouldGiveAnAbsurdFaceCount) {
    const fs::path dir = writeCube("limits_master_edge");
    const std::string base = "master " + (dir / "cube.stl").string() + " --out " + (dir / "m").string();
    CliRun r = runVitrine(base + " --edge 1e-3");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("cube.stl: remesh: an edge length of 0.001 mm on a surface of 600 mm^2 would give about 779422863 faces"),
              std::string::npos) << r.output;
    EXPECT_NE(r.output.find("over the limit of 50000000"), std::string::npos) << r.output;
    EXPECT_LT(r.seconds, 30.0) << "the refusal must come before any remeshing";
    // A sensible edge on the same cube still remeshes: 2 mm gives about 600 / (0.433 * 4) = 346 faces.
    r = runVitrine(base + " --edge 2 --max-distance 0");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(fs::exists(dir / "m" / "master.glb")) << r.output;
}

// --max-megapixels is taken by every command and sets the image reader's one limit (vitrine/image.h):
// `vitrine noise` on a 20-byte PPM header claiming 32768^2 is refused by the default, a real 100 x 50
// PNG (5000 pixels) is refused under --max-megapixels 0.004 and measured without it.
TEST(InputLimitsCli, maxMegapixelsIsOneSettingForEveryImageCommand) {
    const fs::path dir = test::scratchDir("limits_megapixels");
    test::writeText(dir / "huge.ppm", "P6\n32768 32768\n255\n");
    CliRun r = runVitrine("noise " + (dir / "huge.ppm").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find((dir / "huge.ppm").string() + ": image size 32768x32768x3 is 1073741824 pixels, over the limit of 268.4 megapixels"),
              std::string::npos) << r.output;
    EXPECT_LT(r.seconds, 10.0);

    std::string ppm = "P6\n100 50\n255\n";
    for (int i = 0; i < 100 * 50; ++i) ppm += std::string{char(40 + i % 7), char(90), char(140 + i % 5)};
    test::writeText(dir / "small.ppm", ppm);
    r = runVitrine("noise " + (dir / "small.ppm").string() + " --max-megapixels 0.004");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("small.ppm: image size 100x50x3 is 5000 pixels, over the limit of 0.004 megapixels"), std::string::npos) << r.output;
    r = runVitrine("denoise " + (dir / "small.ppm").string() + " --out " + (dir / "d.png").string() + " --max-megapixels=0.004");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("small.ppm: image size 100x50x3 is 5000 pixels"), std::string::npos) << r.output;
    r = runVitrine("noise " + (dir / "small.ppm").string() + " --max-megapixels 5000");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("--max-megapixels: 5000 is outside"), std::string::npos) << r.output;
    r = runVitrine("noise " + (dir / "small.ppm").string());
    EXPECT_EQ(r.code, 0) << r.output;
}

// JSON inputs with a key of the wrong type: `j.value(key, fallback)` threw nlohmann::type_error, which
// main() reported as exit 3 "internal error". Now exit 2, naming the file and the key.
TEST(InputLimitsCli, jsonInputsWithWrongTypesAreInputErrors) {
    const fs::path dir = test::scratchDir("limits_json");
    test::writeText(dir / "img.ppm", "P6\n2 2\n255\n" + std::string(12, char(100)));
    const std::string profile = R"({"vitrine_colour_profile":1,"method":"linear","gains":[1,1,1],
        "matrix":[1,0,0,0,1,0,0,0,1],"tone_exponent":1,)";
    test::writeText(dir / "enc.json", profile + R"("input_encoding":5})");
    test::writeText(dir / "ref.json", profile + R"("reference":["x"]})");
    test::writeText(dir / "method.json", R"({"vitrine_colour_profile":1,"method":7})");
    struct Case {
        const char* file;
        const char* message;
    } cases[] = {
        {"enc.json", "enc.json: 'input_encoding' must be a string, not number"},
        {"ref.json", "ref.json: 'reference' must be a string, not array"},
        {"method.json", "method.json: 'method' is missing or not a string"},
    };
    for (const auto& c : cases) {
        const CliRun r = runVitrine("color apply " + (dir / "img.ppm").string() + " --profile " + (dir / c.file).string() +
                                    " --out " + (dir / "out").string());
        EXPECT_EQ(r.code, 2) << c.file << "\n" << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    }
    test::writeText(dir / "noise.json", R"({"chart":"yes","sigma_estimate":2})");
    const CliRun r = runVitrine("denoise " + (dir / "img.ppm").string() + " --out " + (dir / "d").string() + " --noise-report " +
                                (dir / "noise.json").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("noise.json: 'chart' must be true or false, not string"), std::string::npos) << r.output;
}

// Out of memory is an input too large for the machine, not a bug: exit 2 with a message (it was exit 3
// "internal error: std::bad_alloc"). A header of 16384 x 16384 x 3 (805 MB, within the pixel limit) under
// a 900 MB address-space limit (the binary's libraries take over 300 MB of it).
TEST(InputLimitsCli, outOfMemoryIsAnInputErrorNotAnInternalOne) {
#if defined(__SANITIZE_ADDRESS__)
    // A build-configuration limit, not missing data: ASan reserves terabytes of shadow address space
    // (no ulimit -v possible) and aborts on out-of-memory instead of throwing std::bad_alloc.
    GTEST_SKIP() << "AddressSanitizer builds cannot produce std::bad_alloc";
#endif
    const fs::path dir = test::scratchDir("limits_oom");
    test::writeText(dir / "big.ppm", "P6\n16384 16384\n255\n");
    std::string out;
    const int code = test::runCommand("bash -c 'ulimit -v 900000; exec " + test::vitrineBinary().string() + " noise " +
                                          (dir / "big.ppm").string() + "'",
                                      &out);
    EXPECT_EQ(code, 2) << out;
    EXPECT_NE(out.find("vitrine noise: out of memory: the input is too large for this machine's memory"), std::string::npos) << out;
    EXPECT_EQ(out.find("internal error"), std::string::npos) << out;
}

// The readers' refusals reach the user as exit 2 with the reader's message, for every scan format.
TEST(InputLimitsCli, hostileScansEndWithExit2AndTheReadersMessage) {
    const fs::path dir = test::scratchDir("limits_scans");
    test::writeText(dir / "zeros.gltf", R"({"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
        "accessors":[{"componentType":5126,"count":268435456,"type":"VEC3"}]})");
    test::writeText(dir / "claims.ply", "ply\nformat ascii 1.0\nelement vertex 100\nproperty float x\nproperty float y\n"
                                        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n");
    test::writeText(dir / "escape.obj", "mtllib ../../../../../../../../etc/passwd\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    struct Case {
        const char* file;
        const char* message;
    } cases[] = {
        {"zeros.gltf", "zeros.gltf: mesh 0 primitive 0 POSITION: accessor 0: has no bufferView (268435456 zero elements"},
        {"claims.ply", "claims.ply: truncated ascii PLY: the header's element counts need at least 602 characters of data but only 6 follow"},
        {"escape.obj", "escape.obj line 1: mtllib '../../../../../../../../etc/passwd' leaves the OBJ's folder"},
    };
    for (const auto& c : cases) {
        const CliRun r = runVitrine("master " + (dir / c.file).string() + " --out " + (dir / "m").string());
        EXPECT_EQ(r.code, 2) << c.file << "\n" << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
        EXPECT_LT(r.seconds, 10.0) << c.file;
    }
}
