#pragma once
// The pieces of `runProcess` (process.h), one file each: the scan chain (scan_chain.cpp), the evidence
// (evidence.cpp), the master's deviation map (master_deviation.cpp), the photographs' preparation
// (photo_prep.cpp), the turntable cut (turntable_cut.cpp) and the colour from the photos (photo_colour.cpp).
#include "vitrine/pipeline/bake/bake.h"
#include "vitrine/pipeline/process/photos.h"
#include "vitrine/pipeline/process/process.h"
#include "vitrine/pipeline/report/image_metrics.h"
#include "vitrine/pipeline/report/report_html.h"

#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace vitrine::pipeline::process::detail {

// printf into a std::string of whatever length it takes (the figures' lines, and JSON sections that embed
// other stages' reports).
template <typename... Args> std::string format(const char* fmt, Args... args) {
    const int n = std::snprintf(nullptr, 0, fmt, args...);
    if (n <= 0) return {};
    std::string s(size_t(n) + 1, '\0');
    std::snprintf(s.data(), s.size(), fmt, args...);
    s.resize(size_t(n));
    return s;
}
// A JSON string literal (quotes and escapes).
std::string jsonString(const std::string& s);

// Counts the steps and announces each (Callbacks::step).
struct Steps {
    int done = 0, total = 0;
    const Callbacks* callbacks = nullptr;
    void next(const std::string& what) {
        ++done;
        if (callbacks && callbacks->step) callbacks->step(done, total, what);
    }
};

inline void warn(const Callbacks& c, const std::string& message) {
    if (c.warn) c.warn(message);
}

// A check that failed: the package is still written, the CLI exits 1.
inline void failCheck(ProcessResult& result, const std::string& why) {
    result.checksPassed = false;
    result.failedChecks.push_back(why);
}

// What the scan chain needs beyond the settings: where the scan is, and what the stages before it made.
struct ScanChainInput {
    std::filesystem::path scan;                 // the mesh the master reads
    // What report.json's `source` (report.html's title) names instead of `scan`, when not empty: from photos,
    // the photos, since `scan` lies in the staging folder, whose name is gone once the package is published.
    std::string source;
    double scanUnitToMm = 1.0;                  // for its picture (PLY/OBJ/STL in the master's read unit)
    std::vector<report::Picture> pictures;      // pictures of the stages before (the chart shot)
    std::vector<std::pair<std::string, std::string>> sections; // report.json sections of the stages before (JSON)
    // The diffuse maps' colour source, made once the master exists and before it is written (the photos'
    // projection, which recolours the master's vertices too); may be empty. `json`: its report section.
    std::function<Result<std::shared_ptr<const bake::SurfaceColour>>(master::MasterResult&, std::string* json)> colourFor;
    // The held-out photos' evidence (issue 15 part 4), once the levels are baked: the lightest level's glb
    // rendered from each held-out photo's camera; returns report.json's "held_out" section (empty: none).
    std::function<Result<std::string>(const std::filesystem::path& stage, const std::filesystem::path& lodGlb, PictureRenderer& renderer,
                                      std::vector<report::Picture>& pictures, ProcessResult& result)>
        heldOut;
};

// master -> derive -> pictures -> bake -> pictures -> evidence -> report.json, report.html, all into `stage`.
Result<void> runScanChain(const std::filesystem::path& stage, const ScanChainInput& input, const master::MasterSettings& masterSettings,
                          const Settings& settings, PictureRenderer* renderer, const Callbacks& callbacks, Steps& steps,
                          ProcessResult& result, std::vector<report::Picture>& pictures);
int scanChainSteps(const Settings& settings);

// DIR/master_deviation.glb (the scan coloured by the master's signed distance from it) and its report
// section; returns the colour range (mm).
Result<double> writeMasterDeviation(const std::filesystem::path& dir, const master::MasterResult& m);

// The evidence (issue 7): the lightest level rendered with and without its maps against the master.
struct EvidenceFigures {
    report::ImageComparison without, with;
    bool closer = false, hurt = false;
};
// Compares, and decides: maps that make the model look worse than none at all by 1 dB mean a bad bake.
Result<EvidenceFigures> compareEvidence(const ImageData& master, const ImageData& plain, const ImageData& maps);
// `reference`: the picture compared with (pictures/master.png, or pictures/scan_textured.png for a textured scan).
std::string evidenceJson(const std::string& lod, const PictureCamera& camera, const EvidenceFigures& e, const std::string& reference);

// The scan without its turntable: faces whose centroid is under `heightMm` above the marker plane (y = 0)
// are removed, then the islands left that never rise above scrapFactor x heightMm (turntable scraps; none
// when scrapFactor is 0; the highest island always stays), then the vertices no face uses. Writes `out`
// (binary PLY, mm, vertex colours kept). Returns the faces kept and removed (scraps included).
struct CutFigures {
    size_t kept = 0, removed = 0;
    size_t scraps = 0, scrapFaces = 0; // islands removed as turntable scraps, and their faces
    double heightMm = 0;
};
Result<CutFigures> cutTurntable(const std::filesystem::path& scan, const std::filesystem::path& out, double heightMm, double scrapFactor);

// What the projection leaves for the held-out evidence.
struct ProjectionState {
    std::shared_ptr<const texture::ProjectedColour> projection;
    std::vector<texture::PhotoView> heldOut; // the photos the projection left out, as read for it
    master::TriMesh master;
};
// The colour source from the photos of the reconstruction workspace (texture/projective.h), for
// PhotoSettings::projectColour; recolours master.master's vertices from the same projection. Every
// heldOutEvery-th photo (by name; 0: none) takes no part, for the held-out evidence; `state` gets them.
Result<std::shared_ptr<const bake::SurfaceColour>> projectedColour(const std::filesystem::path& workspace, master::MasterResult& master,
                                                                   const texture::ProjectSettings& settings, int heldOutEvery,
                                                                   std::string* reportJson, const ProgressFn& progress, ProjectionState* state);
// held_out.cpp: the held-out photos against the lightest level rendered from their cameras under the
// estimated capture lighting (PSNR, CIEDE2000 over the pixels where the master is seen, 2 px in from its
// silhouette); the "held_out" section's JSON.
Result<std::string> heldOutEvidence(const std::filesystem::path& stage, const std::filesystem::path& lodGlb,
                                    const ProjectionState& state, PictureRenderer& renderer, std::vector<report::Picture>& pictures,
                                    ProcessResult& result);

} // namespace vitrine::pipeline::process::detail
