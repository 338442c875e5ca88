#pragma once
// The master stage (docs/architecture.md): scan -> repair -> scale/align -> classify -> isotropic remesh ->
// DIR/master.glb, DIR/master.ply, DIR/report.json. All lengths in millimetres; glTF in metres.
// docs/report.md documents every field of report.json.
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/classify.h"
#include "vitrine/pipeline/master/remesh.h"
#include "vitrine/pipeline/master/repair.h"
#include "vitrine/pipeline/master/scale_align.h"
#include "vitrine/pipeline/master/units_check.h"
#include "vitrine/pipeline/master/surface_sample.h"
#include "vitrine/pipeline/progress.h"

#include <filesystem>
#include <string>

namespace vitrine::pipeline::master {

struct MasterSettings {
    MeshReadOptions read;              // unitToMm from --units
    bool unitsExplicit = false;        // --units was given: an implausible size (units_check.h) only warns
    RepairSettings repair;
    ScaleSettings scale;               // markers / targets; reference set by referencePath
    std::filesystem::path referencePath; // optional ICP reference mesh (read in mm; glTF in metres)
    ClassifySettings classify;
    RemeshSettings remesh;             // targetEdge 0: the classification's; maxDistance < 0: the classification's
    bool remeshEnabled = true;
};

struct MasterResult {
    std::string sourcePath;
    size_t readVertices = 0, readFaces = 0;
    TriMesh input;                     // the repaired, scaled and aligned scan (the reference for distances)
    TriMesh master;
    RepairReport repair;
    ScaleReport scale;
    Classification classification;     // of the input (after repair and scaling)
    Classification masterClassification;
    RemeshReport remesh;
    bool remeshed = false;
    bool scanTextured = false;         // the scan has a base colour texture with UVs (master/base_colour.h)
    std::string colourSource;          // where master's vertex colours come from, when not the scan's vertices (report.json "colour_source")
    std::vector<std::string> warnings; // for the operator (the CLI prints them; report.json lists them)
    DistanceStats inputToMaster, masterToInput; // mm, at vertices and face centroids, on the final master
    DenseDistanceStats inputToMasterDense, masterToInputDense; // mm, area-uniform random points (surface_sample.h)
    double seconds = 0;
};

// Errors: an unreadable scan, a failed repair or scale step, and a scan whose size after the scale step is
// implausible for an artefact in the unit it was read in, unless settings.unitsExplicit (units_check.h).
Result<MasterResult> buildMaster(const std::filesystem::path& scan, const MasterSettings& settings, const ProgressFn& progress = {});

// report.json's text (docs/report.md).
std::string masterReportJson(const MasterResult& result, const MasterSettings& settings);

// Writes DIR/master.glb, DIR/master.ply (binary, double positions) and DIR/report.json. The files
// are written into a private staging folder inside DIR and renamed into place only when all three
// are complete (report.json last), so a failed or killed run leaves no partial package.
Result<void> writeMasterPackage(const std::filesystem::path& dir, const MasterResult& result, const MasterSettings& settings);

} // namespace vitrine::pipeline::master
