// Units sanity (pipeline/master/units_check.h): a scan whose size is implausible for an artefact in the unit
// it was read in is refused with the likely unit, unless --units was given, which turns it into a warning.
#include "mesh_fixtures.h"
#include "vitrine/ply_writer.h"
#include "vitrine/pipeline/master/master.h"
#include "vitrine/pipeline/master/units_check.h"

#include "testsupport.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

using namespace vitrine;
using namespace vitrine::pipeline::master;

namespace {

std::string vitrineCmd() { return "'" + test::vitrineBinary().string() + "'"; }
std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

SizeCheck check(double diagonalMm, double unitToMm, bool explicitUnits, bool gltf = false, double scale = 1.0) {
    SizeCheckInput in;
    in.scan = "scan.ply";
    in.diagonalMm = diagonalMm;
    in.unitToMm = unitToMm;
    in.unitsExplicit = explicitUnits;
    in.gltf = gltf;
    in.scaleStepFactor = scale;
    return checkArtefactSize(in);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

} // namespace

TEST(UnitsCheck, aScanInMetresReadAsMillimetresIsRefusedWithTheLikelyUnit) {
    const SizeCheck c = check(0.25, 1.0, false);
    EXPECT_TRUE(c.refuse);
    EXPECT_TRUE(has(c.message, "scan.ply is 0.25 mm across: did you mean --units m?")) << c.message;
    EXPECT_TRUE(has(c.message, "with --units m it is 250 mm")) << c.message;
    // 0.4 read as mm: as cm it would be 4 mm, as in 10 mm, as m 40 cm; the one nearest a typical artefact
    // (30 cm) is m. A 5-unit scan is plausible as mm (whatever its real unit), so it passes.
    EXPECT_TRUE(has(check(0.4, 1.0, false).message, "--units m?")) << check(0.4, 1.0, false).message;
    EXPECT_TRUE(check(5.0, 1.0, false).message.empty());
}

TEST(UnitsCheck, theBoundsAreOneMillimetreAndTwentyMetres) {
    EXPECT_TRUE(check(1.0, 1.0, false).message.empty());
    EXPECT_TRUE(check(20000.0, 1.0, false).message.empty());
    EXPECT_TRUE(check(0.999, 1.0, false).refuse);
    EXPECT_TRUE(check(20001.0, 1000.0, false).refuse);
    // A bust in mm read with the default: nothing to say.
    EXPECT_TRUE(check(450.0, 1.0, false).message.empty());
}

TEST(UnitsCheck, explicitUnitsOnlyWarnAndSuggestTheUnitThatFits) {
    const SizeCheck c = check(250000.0, 1000.0, true); // a 250 mm scan in mm, read with --units m
    EXPECT_FALSE(c.refuse);
    EXPECT_EQ(c.message.rfind("warning: ", 0), 0u) << c.message;
    EXPECT_TRUE(has(c.message, "is 250 m across: did you mean --units mm?")) << c.message;
    EXPECT_TRUE(has(c.message, "kept because --units was given")) << c.message;
}

TEST(UnitsCheck, noUnitFitsOrTheUnitIsNotTheCause) {
    // 250 m in mm: no smaller unit exists.
    EXPECT_TRUE(has(check(250000.0, 1.0, false).message, "no --units makes it an artefact's size")) << check(250000.0, 1.0, false).message;
    // glTF is in metres: the hint is --scale, not --units.
    const SizeCheck g = check(0.25, 1.0, false, true);
    EXPECT_TRUE(g.refuse);
    EXPECT_TRUE(has(g.message, "glTF")) << g.message;
    EXPECT_FALSE(has(g.message, "did you mean")) << g.message;
    // After marker scaling the size is the markers' doing.
    EXPECT_TRUE(has(check(0.25, 1000.0, false, false, 0.001).message, "--scale distances")) << check(0.25, 1000.0, false, false, 0.001).message;
}

TEST(UnitsCheckCli, plyInMetresWithoutUnitsExitsTwoAndWithUnitsBuildsTheMaster) {
    const auto dir = test::scratchDir("units_cli");
    // A cube 0.1443 m on a side: its diagonal is 0.25 (m), a 25 cm artefact.
    const double h = 0.25 / std::sqrt(3.0) / 2.0;
    ASSERT_TRUE(writePly(dir / "cube_m.ply", test::gridCube(float(h), 4)));
    std::string out;
    EXPECT_EQ(test::runCommand(vitrineCmd() + " master " + q(dir / "cube_m.ply") + " --out " + q(dir / "a"), &out), 2) << out;
    EXPECT_TRUE(has(out, "cube_m.ply is 0.25 mm across: did you mean --units m?")) << out;
    EXPECT_FALSE(std::filesystem::exists(dir / "a" / "report.json"));
    EXPECT_EQ(test::runCommand(vitrineCmd() + " process " + q(dir / "cube_m.ply") + " --out " + q(dir / "p"), &out), 2) << out;
    EXPECT_TRUE(has(out, "did you mean --units m?")) << out;
    EXPECT_FALSE(std::filesystem::exists(dir / "p"));

    // The right unit: a 250 mm master, no warning.
    ASSERT_EQ(test::runCommand(vitrineCmd() + " master " + q(dir / "cube_m.ply") + " --units m --no-remesh --out " + q(dir / "b"), &out), 0) << out;
    EXPECT_FALSE(has(out, "warning")) << out;
    std::ifstream fb(dir / "b" / "report.json");
    const auto jb = nlohmann::json::parse(fb);
    EXPECT_NEAR(jb["classification"]["diagonal_mm"].get<double>(), 250.0, 0.01);
    EXPECT_TRUE(jb["warnings"].empty());

    // An explicit but implausible unit: written, with the warning on stderr and in report.json.
    ASSERT_EQ(test::runCommand(vitrineCmd() + " master " + q(dir / "cube_m.ply") + " --units mm --no-remesh --out " + q(dir / "c"), &out), 0) << out;
    EXPECT_TRUE(has(out, "warning: " + (dir / "cube_m.ply").string() + " is 0.25 mm across: did you mean --units m?")) << out;
    std::ifstream fc(dir / "c" / "report.json");
    const auto jc = nlohmann::json::parse(fc);
    ASSERT_EQ(jc["warnings"].size(), 1u);
    EXPECT_TRUE(has(jc["warnings"][0].get<std::string>(), "did you mean --units m?"));
}
