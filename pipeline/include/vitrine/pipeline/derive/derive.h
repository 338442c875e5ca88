#pragma once
// The derived-models stage (docs/architecture.md): master -> mid-poly and low-poly LoDs by quadric decimation,
// each measured against the master (deviation.h). Outputs, in DIR/derived/:
//   NAME.glb            the LoD (metres, like every glTF; vertex colours kept when the master has them)
//   NAME_deviation.glb  the same surface, subdivided to about the master's density, with its signed
//                       deviation from the master per vertex as COLOR_0 (blue -range .. white 0 ..
//                       red +range, linear RGBA; deviation.h, deviationColourMap), for the viewer
// and the report: a "derived" section merged into DIR/report.json when that file exists (the master
// stage's fields are kept untouched), else DIR/derived/report.json. Every file appears atomically;
// the report is written last.
// Budgets: explicit (LodSpec::triangles > 0), else the master's report.json recommendations
// (master.classification.recommendations.{mid,low}_triangles, looked for in DIR/report.json, then next
// to the master file), else 10 % (mid) and 1 % (low) of the master's triangles; never more than the
// master has.
// Method::Quad (pipeline/quad/quad_remesh.h) remeshes instead of decimating: an explicit budget
// (--lod mid:N) is the number of faces (quads + triangles); a default budget, a triangle count, is
// halved so that the triangulated glTF has about that many triangles. Each level is then also written
// as DIR/derived/NAME.obj with its quads kept (for modellers; mm), and NAME.glb holds the quads split
// along their shorter diagonal. The report adds quad and triangle counts and the quad fraction; the
// deviation is measured on the triangulated mesh, like the decimated levels. The level named "quad"
// (kQuadLevel) is always quad-dominant, so one run can write decimated mid and low levels and a
// quad-dominant one (`vitrine process` does).
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/derive/decimate.h"
#include "vitrine/pipeline/derive/deviation.h"
#include "vitrine/pipeline/progress.h"
#include "vitrine/pipeline/quad/quad_remesh.h"

#include <filesystem>
#include <string>
#include <vector>

namespace vitrine::pipeline::derive {

enum class Method { Decimate, Quad };

struct LodSpec {
    std::string name;     // file stem: "mid", "low", ...
    size_t triangles = 0; // 0: default budget
};

// The level named "quad" is quad-dominant whatever DeriveSettings::method says; its default budget is
// as many faces as the low level's default triangles (so its glTF has about twice low's triangles):
// the modellers' and restorers' model, between mid and low.
inline constexpr const char* kQuadLevel = "quad";

struct DeriveSettings {
    MeshReadOptions read;
    std::vector<LodSpec> lods{{"mid", 0}, {"low", 0}};
    Method method = Method::Decimate;
    DecimateSettings decimate; // targetTriangles is set per LoD
    quad::QuadRemeshSettings quad; // Method::Quad; targetFaces is set per LoD
    DeviationSettings deviation;
    // The deviation colour maps' range (mm); <= 0: sigmaClamp * sigma, of the level with the largest
    // sigma when commonColourRange, else of each level. A common range lets the maps of the levels be
    // compared by eye (a lighter level is redder and bluer); each level's own makes each map use its
    // whole scale.
    double colourRangeMm = 0;
    double sigmaClamp = 2.0;
    bool commonColourRange = true;
};

struct LodResult {
    LodSpec spec;             // triangles = the budget actually used
    Method method = Method::Decimate; // the method that made this level
    std::string budgetSource; // "explicit", "recommendation", "fraction"
    master::TriMesh mesh;
    DecimateReport decimate;  // Method::Decimate (reachedBudget is also set by Method::Quad)
    quad::QuadMesh quads;     // Method::Quad: the quad-dominant mesh (mesh is its triangulation)
    quad::QuadRemeshReport quad;
    size_t targetFaces = 0;   // Method::Quad: the face budget
    DeviationReport deviation;
    double colourRangeMm = 0;
    master::TriMesh deviationMap; // deviationColourMap of mesh (NAME_deviation.glb)
};

struct DeriveResult {
    std::string masterPath;
    size_t masterVertices = 0, masterTriangles = 0;
    std::vector<LodResult> lods;
    double seconds = 0;
};

Result<DeriveResult> deriveModels(const std::filesystem::path& masterPath, const std::filesystem::path& dir,
                                  const DeriveSettings& settings, const ProgressFn& progress = {});

// The "derived" section (JSON text).
std::string derivedReportJson(const DeriveResult& result, const DeriveSettings& settings);

// Writes the files described above. Returns the path of the report it wrote.
Result<std::filesystem::path> writeDerivedPackage(const std::filesystem::path& dir, const DeriveResult& result,
                                                  const DeriveSettings& settings);

// Writes a mesh as a glb the way the package does (atomically): normals split at creaseAngleDeg (0:
// smooth), the scans' plaster material (master::scanMaterial; white under vertex colours, so a
// deviation map shows its colours as they are), and, when deviationRangeMm > 0, the map's scale in
// asset.extras.vitrine_deviation. Used for the levels, their deviation maps, the master's map
// (`vitrine process`) and `vitrine compare --colormap`.
Result<void> writeModelGlb(const std::filesystem::path& path, const master::TriMesh& mesh, const std::string& name,
                           const std::string& sourcePath, double creaseAngleDeg = 0.0, double deviationRangeMm = 0.0);

} // namespace vitrine::pipeline::derive
