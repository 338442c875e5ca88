// PatchMatch stereo benchmark (issue 14; docs/mvs.md, "Measured").
//   mvs_bench [--size WxH] [--threads N] [--views N] [--geometric SWEEPS] [--iterations SWEEPS] [--per-pixel-sources M]
//   (the sweep counts default to MvsSettings')
// Renders a scene (two textured spheres before a wall, a tilted floor) into N parallel cameras on a
// horizontal line (default 4, 640x480 px, f = image width, 90 mm apart), the first two a rectified
// pair. Sparse points are sampled from the truth, as structure from motion would give them, and the
// source views and depth ranges come from them (selectSourceViews, depthRangesFromSparse). Then:
//   * Vitrine's PatchMatch on the pair, and on all N views;
//   * OpenCV's StereoSGBM on the pair (left = view 0), 8-bit images, disparities to depth by f B / d;
// each with CPU seconds (getrusage: all threads), wall seconds, the disparity error against the truth
// (median, p90, fraction over 1 px) and the completeness on view 0, and the ratio of the two.
#include "mvs_scene.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace vitrine::pipeline::mvs;
using namespace vitrine::test::mvs;

namespace {

double cpuSeconds() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}
double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void print(const char* name, const Accuracy& a, double cpu, double wall) {
    std::printf("%-28s median %.3f px  p90 %.3f px  >1px %.4f  completeness %.3f  normal median %s  CPU %.2f s  wall %.2f s\n", name,
                a.medianPx, a.p90Px, a.outliers, a.completeness,
                a.medianNormalDeg < 1e8 ? (std::to_string(a.medianNormalDeg).substr(0, 5) + " deg").c_str() : "-", cpu, wall);
}

} // namespace

int main(int argc, char** argv) {
    int w = 640, h = 480, threads = 0, nViews = 4, geometric = -1, iterations = -1, perPixel = -1;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--size" && i + 1 < argc && std::sscanf(argv[i + 1], "%dx%d", &w, &h) == 2) ++i;
        else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
        else if (a == "--views" && i + 1 < argc) nViews = std::atoi(argv[++i]);
        else if (a == "--geometric" && i + 1 < argc) geometric = std::atoi(argv[++i]);
        else if (a == "--iterations" && i + 1 < argc) iterations = std::atoi(argv[++i]);
        else if (a == "--per-pixel-sources" && i + 1 < argc) perPixel = std::atoi(argv[++i]);
        else {
            std::fprintf(stderr, "usage: mvs_bench [--size WxH] [--threads N] [--views N (>= 2)] [--geometric SWEEPS] [--iterations SWEEPS] [--per-pixel-sources M]\n");
            return 2;
        }
    }
    if (w < 64 || h < 48 || nViews < 2 || nViews > 8) {
        std::fprintf(stderr, "mvs_bench: size at least 64x48, views 2..8\n");
        return 2;
    }
    const double f = w, baseline = 90;
    Scene scene;
    scene.planes.push_back({{0, 0, -1500}, {0, 0, 1}});      // wall
    scene.planes.push_back({{0, -260, -1000}, {0, 1, 0.15}}); // floor, tilted towards the cameras
    scene.spheres.push_back({{-120, -40, -1000}, 180});
    scene.spheres.push_back({{230, 60, -1150}, 120});
    scene.texturePeriod = 80;
    std::vector<View> views;
    // Camera order: 0 and 1 the rectified pair, then the others outwards (left, then right again).
    const double xs[8] = {0, 1, -1, 2, -2, 3, -3, 4};
    for (int i = 0; i < nViews; ++i) {
        const Vec3 eye{xs[i] * baseline, 0, 0};
        views.push_back(lookAt(eye, {eye[0], 0, -1000}, f, w, h));
        views.back().name = "view" + std::to_string(i);
    }
    const auto tr = std::chrono::steady_clock::now();
    for (int i = 0; i < nViews; ++i) render(scene, views[size_t(i)], 100u + unsigned(i));
    std::vector<Truth> truths;
    for (int i = 0; i < nViews; ++i) truths.push_back(truthFor(scene, views, i));
    // Sparse points: every 12th pixel's truth point, seen by the views that see it.
    std::vector<SparsePoint> sparse;
    for (int i = 0; i < nViews; ++i)
        for (int y = 6; y < h; y += 12)
            for (int x = 6; x < w; x += 12) {
                const size_t p = size_t(y) * size_t(w) + size_t(x);
                if (!truths[size_t(i)].covisible[p]) continue;
                const View& v = views[size_t(i)];
                const double z = truths[size_t(i)].depth[p];
                const double c[3] = {(x - v.cx) / v.fx * z, (y - v.cy) / v.fy * z, z};
                SparsePoint sp;
                for (int k = 0; k < 3; ++k)
                    sp.position[size_t(k)] = v.R[size_t(k)] * (c[0] - v.t[0]) + v.R[size_t(3 + k)] * (c[1] - v.t[1]) +
                                             v.R[size_t(6 + k)] * (c[2] - v.t[2]);
                sp.views.push_back(i);
                for (int j = 0; j < nViews; ++j) {
                    if (j == i) continue;
                    const View& o = views[size_t(j)];
                    double q[3];
                    for (int r = 0; r < 3; ++r)
                        q[r] = o.R[size_t(3 * r)] * sp.position[0] + o.R[size_t(3 * r + 1)] * sp.position[1] +
                               o.R[size_t(3 * r + 2)] * sp.position[2] + o.t[size_t(r)];
                    const Hit hit = castRay(scene, cameraCentre(o), {sp.position[0] - cameraCentre(o)[0],
                                                                     sp.position[1] - cameraCentre(o)[1],
                                                                     sp.position[2] - cameraCentre(o)[2]});
                    const double u = o.fx * q[0] / q[2] + o.cx, vv = o.fy * q[1] / q[2] + o.cy;
                    if (q[2] > 0 && u >= 0 && vv >= 0 && u <= w - 1 && vv <= h - 1 && hit.ok && std::abs(hit.t - 1) < 1e-4)
                        sp.views.push_back(j);
                }
                if (sp.views.size() >= 2) sparse.push_back(sp);
            }
    std::printf("scene: %d views %dx%d, f %.0f px, baseline %.0f mm, %zu sparse points; rendering %.1f s\n", nViews, w, h, f,
                baseline, sparse.size(), since(tr));
    if (auto ok = depthRangesFromSparse(views, sparse); !ok) {
        std::fprintf(stderr, "%s\n", ok.message().c_str());
        return 1;
    }
    auto selected = selectSourceViews(views, sparse);
    if (!selected) {
        std::fprintf(stderr, "%s\n", selected.message().c_str());
        return 1;
    }
    MvsSettings settings;
    settings.threads = threads;
    if (geometric >= 0) settings.geometricIterations = geometric;
    if (iterations > 0) settings.iterations = iterations;
    if (perPixel >= 0) settings.perPixelSources = perPixel;

    // Vitrine on the rectified pair.
    const std::vector<View> pair(views.begin(), views.begin() + 2);
    const std::vector<std::vector<SourceView>> pairSources = {{{1, 1}}, {{0, 1}}};
    double c0 = cpuSeconds();
    auto t0 = std::chrono::steady_clock::now();
    auto pairMaps = estimateDepthMaps(pair, pairSources, settings);
    const double cpuPair = cpuSeconds() - c0, wallPair = since(t0);
    if (!pairMaps) {
        std::fprintf(stderr, "%s\n", pairMaps.message().c_str());
        return 1;
    }
    const Accuracy aPair = measure(pairMaps->maps[0], truths[0], f, baseline);

    // Vitrine on all views.
    size_t sourceCount = 0;
    for (const auto& s : *selected) sourceCount += std::min<size_t>(s.size(), size_t(settings.maxSourceViews));
    c0 = cpuSeconds();
    t0 = std::chrono::steady_clock::now();
    auto allMaps = estimateDepthMaps(views, *selected, settings);
    const double cpuAll = cpuSeconds() - c0, wallAll = since(t0);
    if (!allMaps) {
        std::fprintf(stderr, "%s\n", allMaps.message().c_str());
        return 1;
    }
    const Accuracy aAll = measure(allMaps->maps[0], truths[0], f, baseline);
    // Where the N-view outliers are: the share of them within 6 px of an object's outline in the truth
    // (occlusion and contact edges), and the share of all pixels there.
    int outliers = 0, outliersAtEdges = 0, covisible = 0, covisibleAtEdges = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t p = size_t(y) * size_t(w) + size_t(x);
            if (!truths[0].covisible[p]) continue;
            bool edge = false;
            for (int dy = -6; dy <= 6 && !edge; ++dy)
                for (int dx = -6; dx <= 6 && !edge; ++dx) {
                    const int qx = x + dx, qy = y + dy;
                    if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                    edge = truths[0].object[size_t(qy) * size_t(w) + size_t(qx)] != truths[0].object[p];
                }
            ++covisible;
            covisibleAtEdges += edge;
            const float z = allMaps->maps[0].depth[p];
            if (z > 0 && f * baseline * std::abs(1.0 / z - 1.0 / truths[0].depth[p]) > 1.0) {
                ++outliers;
                outliersAtEdges += edge;
            }
        }

    // OpenCV StereoSGBM on the pair: 8-bit images, view 0 left (the source is at +x, so its image
    // content moves left: the left image's disparity is positive).
    cv::Mat left(h, w, CV_8U), right(h, w, CV_8U), disp;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            left.at<uchar>(y, x) = cv::saturate_cast<uchar>(std::lround(views[0].image[size_t(y * w + x)] * 255.0f));
            right.at<uchar>(y, x) = cv::saturate_cast<uchar>(std::lround(views[1].image[size_t(y * w + x)] * 255.0f));
        }
    float maxDisp = 0;
    for (float z : truths[0].depth)
        if (z > 0) maxDisp = std::max(maxDisp, float(f * baseline / z));
    const int numDisp = (int(maxDisp * 1.25f) / 16 + 1) * 16;
    constexpr int kBlock = 5; // OpenCV's sample stereo_match.cpp: P1 = 8 cn b^2, P2 = 32 cn b^2
    auto sgbm = cv::StereoSGBM::create(0, numDisp, kBlock, 8 * kBlock * kBlock, 32 * kBlock * kBlock, 1, 0, 10, 100, 2,
                                       cv::StereoSGBM::MODE_SGBM);
    if (threads > 0) cv::setNumThreads(threads);
    c0 = cpuSeconds();
    t0 = std::chrono::steady_clock::now();
    sgbm->compute(left, right, disp);
    const double cpuSgbm = cpuSeconds() - c0, wallSgbm = since(t0);
    DepthMap sg;
    sg.width = w;
    sg.height = h;
    sg.depth.assign(size_t(w) * size_t(h), 0.0f);
    sg.normal.assign(size_t(w) * size_t(h) * 3, 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const short d = disp.at<short>(y, x); // fixed point, 4 fractional bits; < 0 invalid
            if (d > 0) sg.depth[size_t(y * w + x)] = float(f * baseline / (d / 16.0));
        }
    Accuracy aSgbm = measure(sg, truths[0], f, baseline);
    aSgbm.medianNormalDeg = 1e9; // SGBM gives no normals

    std::printf("accuracy on view 0 over the pixels some other view sees (disparity error for the %.0f mm baseline):\n", baseline);
    print("vitrine patchmatch, pair:", aPair, cpuPair, wallPair);
    print(("vitrine patchmatch, " + std::to_string(nViews) + " views:").c_str(), aAll, cpuAll, wallAll);
    print("opencv StereoSGBM, pair:", aSgbm, cpuSgbm, wallSgbm);
    std::printf("%d-view outliers (> 1 px) within 6 px of an object outline: %d of %d (%.0f %%; such pixels are %.0f %% of all)\n", nViews,
                outliersAtEdges, outliers, 100.0 * outliersAtEdges / std::max(1, outliers), 100.0 * covisibleAtEdges / std::max(1, covisible));
    const double mp = double(w) * h / 1e6;
    std::printf("vitrine CPU-seconds per megapixel per source view: pair %.1f, %d views %.1f (%zu view-source pairs)\n",
                cpuPair / (2 * mp), nViews, cpuAll / (double(sourceCount) * mp), sourceCount);
    std::printf("ratio vitrine(pair, per reference view) / sgbm: CPU %.1f, wall %.1f; median error %.2f, completeness %.2f\n",
                0.5 * cpuPair / cpuSgbm, 0.5 * wallPair / wallSgbm, aPair.medianPx / aSgbm.medianPx,
                aPair.completeness / aSgbm.completeness);
    return 0;
}
