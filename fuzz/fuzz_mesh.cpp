// libFuzzer harness for the one-mesh scan readers (mesh_readers.h): readStl, readPly or readObj, chosen
// at build time (CMake: VITRINE_FUZZ_MESH = 1 STL, 2 PLY, 3 OBJ). PLY and STL inputs are the file itself
// (every encoding: the header or the size picks ASCII or binary). An OBJ input is the .obj text, then
// optionally a NUL byte and the text of its material library, written beside it as "m.mtl" (seeds say
// `mtllib m.mtl`; fuzz/make_seeds.cpp), with a 2x2 PNG "t.png" for map_Kd.
#include "fuzz_support.h"

#include "vitrine/image.h"
#include "vitrine/mesh_readers.h"

#include <cstring>

#ifndef VITRINE_FUZZ_MESH
#error "VITRINE_FUZZ_MESH must be 1 (STL), 2 (PLY) or 3 (OBJ)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
    using namespace vitrine;
    MeshReadOptions options; // the CLI's defaults, textures loaded
    const std::string_view in(reinterpret_cast<const char*>(data), size);
#if VITRINE_FUZZ_MESH == 1
    const auto path = fuzz::writeScratch("input.stl", in);
    auto scene = readStl(path, options);
#elif VITRINE_FUZZ_MESH == 2
    const auto path = fuzz::writeScratch("input.ply", in);
    auto scene = readPly(path, options);
#else
    static const bool texture = [] {
        ImageData t(2, 2, 3, PixelType::U8);
        for (size_t i = 0; i < t.bytes.size(); ++i) t.bytes[i] = std::uint8_t(40 * i);
        return bool(writeImage(fuzz::scratchDir() / "t.png", t));
    }();
    if (!texture) fuzz::contractBroken("cannot write the map_Kd texture");
    const size_t nul = in.find('\0');
    fuzz::writeScratch("m.mtl", nul == std::string_view::npos ? std::string_view() : in.substr(nul + 1));
    const auto path = fuzz::writeScratch("input.obj", in.substr(0, nul));
    auto scene = readObj(path, options);
#endif
    fuzz::checkResult(scene, path.string());
    if (scene) fuzz::checkScene(*scene, true);
    return 0;
}
