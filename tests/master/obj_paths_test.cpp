// OBJ/MTL file names: confined to the OBJ's folder (as glTF URIs are), and names with spaces read.
#include "vitrine/mesh_readers.h"

#include "testsupport.h"

#include <gtest/gtest.h>

using namespace vitrine;
namespace fs = std::filesystem;

namespace {

using test::contains;

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n";

std::string ppm4x4() {
    std::string ppm = "P6\n4 4\n255\n";
    for (int i = 0; i < 16; ++i) ppm += std::string{char(i * 16), char(128), char(255 - i * 16)};
    return ppm;
}

} // namespace

// obj_reader.cpp opened whatever mtllib and map_Kd named: "/etc/passwd", "../../x". They are now confined
// to the OBJ's folder like glTF URIs, symbolic links resolved.
TEST(ObjPaths, mtllibAndTexturesAreConfinedToTheObjFolder) {
    const fs::path top = test::scratchDir("limits_obj_confine");
    const fs::path dir = top / "model";
    fs::create_directories(dir);
    test::writeText(top / "outside.mtl", "newmtl x\nKd 1 0 0\n");
    test::writeText(top / "outside.ppm", ppm4x4());
    fs::create_symlink(top / "outside.mtl", dir / "link.mtl");
    test::writeText(dir / "tex.mtl", "newmtl t\nKd 1 1 1\nmap_Kd ../outside.ppm\n");
    struct Case {
        const char* obj;
        const char* mtllib;
        const char* message;
    } cases[] = {
        {"abs.obj", "/etc/passwd", "abs.obj line 1: mtllib '/etc/passwd' leaves the OBJ's folder"},
        {"up.obj", "../outside.mtl", "up.obj line 1: mtllib '../outside.mtl' leaves the OBJ's folder"},
        {"win.obj", "..\\outside.mtl", "win.obj line 1: mtllib '../outside.mtl' leaves the OBJ's folder"},
        {"link.obj", "link.mtl", "link.obj line 1: mtllib 'link.mtl' leaves the OBJ's folder"},
        {"tex.obj", "tex.mtl", "tex.mtl line 3: map_Kd '../outside.ppm' leaves the OBJ's folder"},
    };
    for (const auto& c : cases) {
        test::writeText(dir / c.obj, std::string("mtllib ") + c.mtllib + "\n" + kTriangle + "f 1/1 2/2 3/3\n");
        auto r = readObj(dir / c.obj);
        ASSERT_FALSE(r.ok()) << c.obj;
        EXPECT_TRUE(contains(r.message(), c.message)) << r.message();
        EXPECT_TRUE(contains(r.message(), fs::weakly_canonical(dir).string())) << r.message();
    }
}

// File names with spaces: "mtllib my materials.mtl" and "map_Kd -s 1 1 1 my texture.ppm" (options, then
// the rest of the line); several names on one mtllib line still work.
TEST(ObjPaths, fileNamesWithSpacesAreRead) {
    const fs::path dir = test::scratchDir("limits_obj_spaces");
    test::writeText(dir / "my texture.ppm", ppm4x4());
    test::writeText(dir / "my materials.mtl", "newmtl stone\nKd 0.5 0.4 0.3\nmap_Kd -s 1 1 1 -bm 1 my texture.ppm\n");
    test::writeText(dir / "a.mtl", "newmtl red\nKd 1 0 0\n");
    test::writeText(dir / "b.mtl", "newmtl green\nKd 0 1 0\n");
    test::writeText(dir / "m.obj", "mtllib my materials.mtl\nmtllib a.mtl b.mtl\n" + kTriangle +
                                       "v 1 1 0\nusemtl stone\nf 1/1 2/2 3/3\nusemtl green\nf 2 4 3\n");
    auto r = readObj(dir / "m.obj");
    ASSERT_TRUE(r.ok()) << r.message();
    ASSERT_EQ(r->materials.size(), 3u);
    EXPECT_EQ(r->materials[0].name, "stone");
    EXPECT_FLOAT_EQ(r->materials[0].baseColorFactor.r, 0.5f);
    ASSERT_EQ(r->images.size(), 1u);
    EXPECT_EQ(r->images[0].width, 4);
    EXPECT_EQ(r->materials[0].baseColorTexture.texture, 0);
    EXPECT_EQ(r->materials[2].name, "green");
    ASSERT_EQ(r->meshes[0].primitives.size(), 2u);
}

// Naming one MTL or one texture many times reads and decodes it once: 200 "mtllib" lines and 50 materials
// sharing one map_Kd give one image and one texture (each repetition decoded the image again).
TEST(ObjPaths, repeatedMtllibAndTexturesAreReadOnce) {
    const fs::path dir = test::scratchDir("limits_obj_repeat");
    test::writeText(dir / "t.ppm", ppm4x4());
    std::string mtl;
    for (int i = 0; i < 50; ++i) mtl += "newmtl m" + std::to_string(i) + "\nmap_Kd t.ppm\n";
    test::writeText(dir / "r.mtl", mtl);
    std::string obj;
    for (int i = 0; i < 200; ++i) obj += "mtllib r.mtl\n";
    test::writeText(dir / "r.obj", obj + kTriangle + "usemtl m7\nf 1/1 2/2 3/3\n");
    auto r = readObj(dir / "r.obj");
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_EQ(r->materials.size(), 50u);
    EXPECT_EQ(r->images.size(), 1u);
    EXPECT_EQ(r->textures.size(), 1u);
    EXPECT_EQ(r->materials[49].baseColorTexture.texture, 0);
}
