// Where the dense stage loses the surface (issue 14, "Coverage of the CLI scan"; docs/mvs.md, "Coverage").
//   coverage_bench [--size WxH] [--per-ring N] [--rings E1,E2,...] [--sources N] [--threads N] [--dir DIR]
//                  [--png DIR] [--min-pixels N,N,...] [--normal-error DEG,...] [--mesh DEPTH]
//                  [--filter-views N] [--filter-cost C] [--geometric N] [--sfm VITRINE --map-size PX]
//                  [--reuse-workspace] [--fuse-only] [--reproj-error PX,...] [--trim T,...] [--depth-margin
//                  M]
// Renders a turntable photo set (tests/reconstruct/photo_set.h) and runs our PatchMatch on its true cameras
// (estimateDense on a truth workspace), keeping each map before filtering and the filter that removed each
// pixel. Per view, of the pixels where the true surface is, it prints the fraction with a depth within 0.5
// and 2 mm of the truth (along the ray) before the filters and after them, and which filter removed the
// good ones (cost, consistency, speckle). Then COLMAP's stereo_fusion for each fusion setting given:
// accuracy (fused points to the true surface) and completeness (area samples of the true surface seen by
// two cameras or more, to the fused points; object and turntable apart). --png writes one picture per view:
// green within 0.5 mm, yellow within 2 mm, red wrong, blue removed by the cost, magenta by consistency,
// cyan as a speckle (the colour darker where the removed depth was wrong), grey no depth, black no surface.
#include "photo_set.h"
#include "surface_samples.h"

#include "vitrine/image.h"
#include "vitrine/mesh_readers.h"
#include "vitrine/pipeline/master/aabb_tree.h"
#include "vitrine/pipeline/master/tri_mesh.h"
#include "vitrine/pipeline/reconstruct/dense.h"
#include "vitrine/pipeline/reconstruct/reconstruct.h"

#include <Eigen/Geometry>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

namespace rc = vitrine::pipeline::reconstruct;
namespace mvs = vitrine::pipeline::mvs;
namespace fs = std::filesystem;
using namespace vitrine::test;

namespace {

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double cpuSeconds() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
           1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

std::vector<double> numbers(const std::string& list) {
    std::vector<double> out;
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ','))
        out.push_back(std::atof(item.c_str()));
    return out;
}

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

struct ViewCoverage {
    size_t truth = 0, raw05 = 0, raw2 = 0, final05 = 0, final2 = 0, finalWrong = 0;
    size_t lostCost = 0, lostConsistency = 0,
           lostSpeckle = 0; // pixels within 2 mm before the filters that a filter removed
    size_t truthTable = 0, final2Table = 0;
    void add(const ViewCoverage& o) {
        truth += o.truth, raw05 += o.raw05, raw2 += o.raw2, final05 += o.final05, final2 += o.final2,
            finalWrong += o.finalWrong;
        lostCost += o.lostCost, lostConsistency += o.lostConsistency, lostSpeckle += o.lostSpeckle;
        truthTable += o.truthTable, final2Table += o.final2Table;
    }
    void print(const char* name) const {
        const double n = double(std::max<size_t>(1, truth));
        std::printf(
            "%-16s truth %6zu px | before filters: %.3f within 0.5 mm, %.3f within 2 mm | after: %.3f, %.3f, "
            "wrong %.3f | "
            "good ones removed by cost %.3f, consistency %.3f, speckle %.3f | turntable after %.3f of %zu\n",
            name, truth, double(raw05) / n, double(raw2) / n, double(final05) / n, double(final2) / n,
            double(finalWrong) / n, double(lostCost) / n, double(lostConsistency) / n,
            double(lostSpeckle) / n, double(final2Table) / double(std::max<size_t>(1, truthTable)),
            truthTable);
    }
};

// World frame of the workspace -> the set's true frame: x -> s A x + b (identity on the true cameras).
struct Similarity {
    double s = 1;
    glm::dmat3 A{1.0};
    glm::dvec3 b{0.0};
};

// Similarity taking the workspace's camera centres onto the true ones (Umeyama 1991).
Similarity alignCentres(const std::vector<glm::dvec3>& from, const std::vector<glm::dvec3>& to) {
    Eigen::Matrix3Xd a(3, Eigen::Index(from.size())), b(3, Eigen::Index(from.size()));
    for (size_t i = 0; i < from.size(); ++i) {
        a.col(Eigen::Index(i)) = Eigen::Vector3d(from[i].x, from[i].y, from[i].z);
        b.col(Eigen::Index(i)) = Eigen::Vector3d(to[i].x, to[i].y, to[i].z);
    }
    const Eigen::Matrix4d T = Eigen::umeyama(a, b, true);
    Similarity sim;
    sim.s = std::cbrt(T.block<3, 3>(0, 0).determinant());
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            sim.A[c][r] = T(r, c) / sim.s;
    sim.b = {T(0, 3), T(1, 3), T(2, 3)};
    return sim;
}

ViewCoverage measureView(const PhotoSet& set, const mvs::View& view, const mvs::DepthMap& m,
                         const Similarity& sim, double discY, const fs::path& png) {
    ViewCoverage c;
    vitrine::ImageData img(m.width, m.height, 3, vitrine::PixelType::U8);
    glm::dmat3 R; // glm is column-major; View::R is row-major
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k)
            R[k][r] = view.R[size_t(3 * r + k)];
    const glm::dvec3 Cws = -glm::transpose(R) * glm::dvec3(view.t[0], view.t[1], view.t[2]);
    const glm::dvec3 C = sim.s * (sim.A * Cws) + sim.b;
    for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x) {
            // The map's pixel (x, y) holds the surface through its centre (the MVS library's convention).
            const glm::dvec3 rc((x - m.cx) / m.fx, (y - m.cy) / m.fy, 1.0);
            const glm::dvec3 dir = glm::normalize(sim.A * (glm::transpose(R) * rc));
            const double t = set.rays->cast(C, dir, nullptr);
            glm::vec3 colour(0.0f);
            if (t > 0) {
                const double rayLength = glm::length(rc);
                const bool table = std::abs((C + t * dir).y - discY) < 1e-3;
                const size_t i = size_t(y) * size_t(m.width) + size_t(x);
                // Along the ray, in true mm.
                auto err = [&](float z) {
                    return z > 0 ? std::abs(sim.s * double(z) * rayLength - t) : 1e30;
                };
                const double eRaw = err(m.unfiltered[i]), eFinal = err(m.depth[i]);
                ++c.truth;
                c.truthTable += table;
                c.raw05 += eRaw <= 0.5, c.raw2 += eRaw <= 2.0;
                c.final05 += eFinal <= 0.5, c.final2 += eFinal <= 2.0;
                c.final2Table += table && eFinal <= 2.0;
                c.finalWrong += m.depth[i] > 0 && eFinal > 2.0;
                const auto why = mvs::Rejection(m.rejected[i]);
                if (eRaw <= 2.0) {
                    c.lostCost += why == mvs::Rejection::Cost;
                    c.lostConsistency += why == mvs::Rejection::Consistency;
                    c.lostSpeckle += why == mvs::Rejection::Speckle;
                }
                const float dim = eRaw <= 2.0 ? 1.0f : 0.45f;
                if (m.depth[i] > 0)
                    colour = eFinal <= 0.5   ? glm::vec3(0, 0.85f, 0)
                             : eFinal <= 2.0 ? glm::vec3(0.9f, 0.9f, 0)
                                             : glm::vec3(1, 0, 0);
                else if (why == mvs::Rejection::Cost)
                    colour = dim * glm::vec3(0.2f, 0.3f, 1);
                else if (why == mvs::Rejection::Consistency)
                    colour = dim * glm::vec3(1, 0, 1);
                else if (why == mvs::Rejection::Speckle)
                    colour = dim * glm::vec3(0, 1, 1);
                else
                    colour = glm::vec3(0.5f);
            }
            for (int k = 0; k < 3; ++k)
                img.set(x, y, k, colour[k]);
        }
    if (!png.empty()) (void)vitrine::writeImage(png, img);
    return c;
}

} // namespace

int main(int argc, char** argv) {
    PhotoSetSpec spec;
    spec.width = 640, spec.height = 480;
    spec.ringElevationsDeg = {20.0, 45.0};
    spec.photosPerRing = 6;
    int sources = 4, threads = 2, meshDepth = 0, mapSize = 0;
    bool fuseOnly = false, reuseWorkspace = false;
    fs::path dir = "/tmp/coverage_bench", pngDir, sfm;
    std::vector<double> minPixels{5}, normalErrors{10}, reprojErrors{2}, trims{7};
    rc::DenseSettings ds;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        if (a == "--size" && more && std::sscanf(argv[i + 1], "%dx%d", &spec.width, &spec.height) == 2)
            ++i;
        else if (a == "--per-ring" && more)
            spec.photosPerRing = std::atoi(argv[++i]);
        else if (a == "--rings" && more)
            spec.ringElevationsDeg = numbers(argv[++i]);
        else if (a == "--sources" && more)
            sources = std::atoi(argv[++i]);
        else if (a == "--threads" && more)
            threads = std::atoi(argv[++i]);
        else if (a == "--dir" && more)
            dir = argv[++i];
        else if (a == "--png" && more)
            pngDir = argv[++i];
        else if (a == "--sfm" && more)
            sfm = argv[++i];
        else if (a == "--map-size" && more)
            mapSize = std::atoi(argv[++i]);
        else if (a == "--min-pixels" && more)
            minPixels = numbers(argv[++i]);
        else if (a == "--normal-error" && more)
            normalErrors = numbers(argv[++i]);
        else if (a == "--reproj-error" && more)
            reprojErrors = numbers(argv[++i]);
        else if (a == "--fuse-only")
            fuseOnly = reuseWorkspace = true; // DIR's workspace and maps from an earlier run
        else if (a == "--reuse-workspace")
            reuseWorkspace = true; // DIR's workspace (cameras) from an earlier run; new maps
        else if (a == "--trim" && more)
            trims = numbers(argv[++i]);
        else if (a == "--mesh" && more)
            meshDepth = std::atoi(argv[++i]);
        else if (a == "--filter-views" && more)
            ds.mvs.filterMinConsistentViews = std::atoi(argv[++i]);
        else if (a == "--filter-cost" && more)
            ds.mvs.filterMaxCost = float(std::atof(argv[++i]));
        else if (a == "--depth-margin" && more)
            ds.depthMargin = std::atof(argv[++i]);
        else if (a == "--geometric" && more)
            ds.mvs.geometricIterations = std::atoi(argv[++i]);
        else {
            std::fprintf(stderr, "usage: coverage_bench [--size WxH] [--per-ring N] [--rings E1,E2] "
                                 "[--sources N] [--threads N] [--dir DIR] [--png DIR]\n"
                                 "       [--sfm VITRINE --map-size PX] [--reuse-workspace] [--fuse-only] "
                                 "[--min-pixels N,...] [--normal-error DEG,...] [--reproj-error PX,...]\n"
                                 "       [--mesh DEPTH] [--trim T,...] [--filter-views N] [--filter-cost C] "
                                 "[--geometric N] [--depth-margin M]\n");
            return 2;
        }
    }
    if (!std::getenv("XDG_RUNTIME_DIR")) { // the Vulkan loader wants one (docs/platform.md)
        const fs::path xdg = dir / "xdg-runtime";
        fs::create_directories(xdg);
        fs::permissions(xdg, fs::perms::owner_all, fs::perm_options::replace);
        setenv("XDG_RUNTIME_DIR", xdg.c_str(), 1);
    }
    // The workspace: the true cameras (writeTruthWorkspace), or with --sfm the CLI's own structure from
    // motion and undistortion (`vitrine reconstruct --sparse-only`, the end-to-end test's options).
    const fs::path ws = dir / (sfm.empty() ? "ws" : "cli");
    fs::remove_all(dir / "photos");
    if (!reuseWorkspace) fs::remove_all(ws);
    auto t0 = std::chrono::steady_clock::now();
    auto set = makePhotoSet(dir / "photos", spec);
    if (!set) return std::fprintf(stderr, "%s\n", set.message().c_str()), 1;
    std::printf("%zu photos of %dx%d rendered in %.1f s\n", set->photos.size(), spec.width, spec.height,
                since(t0));
    if (!reuseWorkspace && sfm.empty())
        if (auto w = writeTruthWorkspace(*set, ws, false); !w)
            return std::fprintf(stderr, "%s\n", w.message().c_str()), 1;
    if (!reuseWorkspace && !sfm.empty()) {
        std::string cmd = sfm.string() + " reconstruct";
        for (const auto& p : set->photos)
            cmd += " " + p.string();
        cmd += " --out " + ws.string() + " --threads " + std::to_string(threads) +
               " --max-features 1500 --sparse-only --max-image-size " +
               std::to_string(mapSize > 0 ? mapSize : std::max(spec.width, spec.height)) + " > " +
               (dir / "cli.log").string() + " 2>&1";
        t0 = std::chrono::steady_clock::now();
        if (std::system(cmd.c_str()) != 0) return std::fprintf(stderr, "failed: %s\n", cmd.c_str()), 1;
        std::printf("structure from motion (vitrine reconstruct --sparse-only): %.1f s\n", since(t0));
    }
    auto model = rc::readTextModel(ws / "sparse");
    if (!model) return std::fprintf(stderr, "%s\n", model.message().c_str()), 1;
    std::vector<glm::dvec3> from, to;
    for (const auto& im : model->images)
        for (const auto& c : set->cameras)
            if (c.name == im.name) from.push_back(im.centre()), to.push_back(c.centre());
    const Similarity sim = sfm.empty() ? Similarity{} : alignCentres(from, to);

    double discY = 1e300;
    for (size_t i = set->object.positions.size(); i < set->surface.positions.size(); ++i)
        discY = std::min(discY, set->surface.positions[i].y);
    if (!fuseOnly) {
        ds.mvs.threads = threads;
        ds.mvs.maxSourceViews = ds.selection.maxSourceViews = sources;
        ds.mvs.keepFilterStages = true;
        ds.keepMaps = true;
        const double cpu0 = cpuSeconds();
        t0 = std::chrono::steady_clock::now();
        auto dense = rc::estimateDense(ws, ds);
        if (!dense) return std::fprintf(stderr, "%s\n", dense.message().c_str()), 1;
        std::printf("dense: %.1f s wall, %.1f CPU-s, %.2f CPU-s per MP per source\n", since(t0),
                    cpuSeconds() - cpu0, dense->cpuSecondsPerMegapixelPerSource);
        if (!pngDir.empty()) fs::create_directories(pngDir);
        ViewCoverage all;
        for (size_t v = 0; v < dense->maps.size(); ++v) {
            const mvs::View& view = dense->mvsViews[v];
            const ViewCoverage c = measureView(*set, view, dense->maps[v], sim, discY,
                                               pngDir.empty() ? fs::path() : pngDir / (view.name + ".png"));
            char name[64];
            std::snprintf(name, sizeof name, "%s (%d src)", view.name.c_str(), dense->views[v].sources);
            c.print(name);
            all.add(c);
            std::printf("%16s depth range %.1f..%.1f mm (true mm: x %.4f)\n", "", view.depthMin * sim.s,
                        view.depthMax * sim.s, sim.s);
        }
        all.print("all views");
    }

    const auto samples = visibleSurfaceSamples(*set, 200000, 2);
    const vitrine::pipeline::master::AabbTree truth(set->surface);
    for (double mp : minPixels)
        for (double ne : normalErrors)
            for (double re : reprojErrors) {
                rc::FuseSettings fs_;
                fs_.colmap.threads = threads;
                fs_.minNumPixels = int(mp);
                fs_.maxNormalError = ne;
                fs_.maxReprojError = re;
                fs_.mesh = false;
                fs_.poissonDepth = meshDepth;
                t0 = std::chrono::steady_clock::now();
                auto fused = rc::fuseAndMesh(ws, fs_);
                if (!fused) return std::fprintf(stderr, "%s\n", fused.message().c_str()), 1;
                const double sec = since(t0);
                fs_.mesh = meshDepth > 0;
                auto points = rc::readFusedPly(fused->fusedPly);
                if (!points) return std::fprintf(stderr, "%s\n", points.message().c_str()), 1;
                std::vector<glm::dvec3> xyz;
                std::vector<double> acc;
                double mean = 0;
                for (const auto& p : *points) {
                    xyz.push_back(sim.s * (sim.A * glm::dvec3(p.position)) + sim.b);
                    acc.push_back(std::sqrt(truth.closest(xyz.back()).distance2));
                    mean += acc.back() / double(points->size());
                }
                const auto d = distancesToPoints(samples, xyz);
                const Completeness c05 = completenessWithin(samples, d, 0.5),
                                   c2 = completenessWithin(samples, d, 2.0);
                // Object completeness (2 mm) by the number of cameras that see the sample, and by the
                // direction of the sample from the object's centre (underside, sides, top).
                size_t byCams[8][2] = {}, byDir[3][2] = {};
                for (size_t k = 0; k < samples.size(); ++k) {
                    if (samples[k].turntable) continue;
                    const int b = std::min(samples[k].cameras, 7);
                    byCams[b][0]++, byCams[b][1] += d[k] <= 2.0;
                    const glm::dvec3 n = glm::normalize(samples[k].position);
                    const int band = n.y < -0.34 ? 0 : n.y < 0.5 ? 1 : 2;
                    byDir[band][0]++, byDir[band][1] += d[k] <= 2.0;
                }
                auto frac = [](const size_t* f) { return double(f[1]) / double(std::max<size_t>(1, f[0])); };
                std::printf("fusion min_num_pixels %d, max_normal_error %.0f, max_reproj_error %.1f: %zu "
                            "points, accuracy median %.3f mean %.3f "
                            "p90 %.3f mm; completeness object %.3f (0.5 mm) %.3f (2 mm), turntable %.3f %.3f "
                            "(%zu + %zu samples); %.1f s\n",
                            int(mp), ne, re, points->size(), percentile(acc, 0.5), mean, percentile(acc, 0.9),
                            c05.object, c2.object, c05.turntable, c2.turntable, c2.objectSamples,
                            c2.turntableSamples, sec);
                std::printf("  object within 2 mm by cameras seeing it:");
                for (int b = 2; b < 8; ++b)
                    std::printf(" %d%s: %.3f of %zu;", b, b == 7 ? "+" : "", frac(byCams[b]), byCams[b][0]);
                std::printf("\n  by direction from the centre: below -20 deg %.3f of %zu, -20..30 deg %.3f "
                            "of %zu, above 30 deg %.3f of %zu\n",
                            frac(byDir[0]), byDir[0][0], frac(byDir[1]), byDir[1][0], frac(byDir[2]),
                            byDir[2][0]);
                if (!fs_.mesh) continue;
                for (double trim : trims) {
                    // The Poisson surface, trimmed, to the true surface and back (same samples).
                    fs_.poissonTrim = trim;
                    t0 = std::chrono::steady_clock::now();
                    auto meshed = rc::fuseAndMesh(ws, fs_);
                    if (!meshed) return std::fprintf(stderr, "%s\n", meshed.message().c_str()), 1;
                    const double meshSec = since(t0);
                    auto scene = vitrine::readScene(meshed->meshPly);
                    if (!scene) return std::fprintf(stderr, "%s\n", scene.message().c_str()), 1;
                    auto mesh = vitrine::pipeline::master::meshFromScene(*scene);
                    if (!mesh) return std::fprintf(stderr, "%s\n", mesh.message().c_str()), 1;
                    for (auto& v : mesh->positions)
                        v = sim.s * (sim.A * v) + sim.b;
                    const vitrine::pipeline::master::AabbTree meshTree(*mesh);
                    std::vector<double> dm(samples.size());
                    for (size_t k = 0; k < samples.size(); ++k)
                        dm[k] = std::sqrt(meshTree.closest(samples[k].position).distance2);
                    std::vector<double> macc;
                    for (const auto& v : mesh->positions)
                        macc.push_back(std::sqrt(truth.closest(v).distance2));
                    const Completeness m05 = completenessWithin(samples, dm, 0.5),
                                       m2 = completenessWithin(samples, dm, 2.0);
                    std::printf("  Poisson depth %d trim %.0f: %zu faces, vertices to truth median %.3f p90 "
                                "%.3f mm; completeness object %.3f (0.5 mm) "
                                "%.3f (2 mm), turntable %.3f %.3f; %.1f s\n",
                                meshDepth, trim, mesh->faces.size(), percentile(macc, 0.5),
                                percentile(macc, 0.9), m05.object, m2.object, m05.turntable, m2.turntable,
                                meshSec);
                }
            }
    return 0;
}
