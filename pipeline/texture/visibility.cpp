// Per photo: a depth map of the master by ray casting (what the photo sees, so that it colours only
// that), each pixel's distance to a depth discontinuity (colours next to a silhouette or an occlusion edge
// are the first to be wrong when a pose is slightly off: Waechter et al. 2014 §4 drop such views), and
// a sharpness image (the gradient magnitude their data term integrates).
#include "texture_internal.h"
#include "vitrine/colour.h"

#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vitrine::pipeline::texture::detail {

ViewMaps buildViewMaps(const PhotoView& view, const bake::MasterRays& rays, int scale) {
    ViewMaps m;
    m.scale = std::max(1, scale);
    m.w = (view.width + m.scale - 1) / m.scale, m.h = (view.height + m.scale - 1) / m.scale;
    const float inf = std::numeric_limits<float>::infinity();
    m.depth.assign(size_t(m.w) * size_t(m.h), inf);
    const glm::dvec3 C = view.centre();
    const glm::dmat3 Rt = glm::transpose(view.R);
    tbb::parallel_for(tbb::blocked_range<int>(0, m.h), [&](const tbb::blocked_range<int>& rows) {
        for (int j = rows.begin(); j < rows.end(); ++j)
            for (int i = 0; i < m.w; ++i) {
                const double x = (i + 0.5) * m.scale, y = (j + 0.5) * m.scale;
                const glm::dvec3 d = glm::normalize(glm::dvec3((x - view.cx) / view.fx, (y - view.cy) / view.fy, 1.0));
                const bake::RayHit h = rays.intersect(C, glm::vec3(Rt * d), 1e8f);
                if (h.hit) m.depth[size_t(j) * size_t(m.w) + size_t(i)] = float(h.t * d.z);
            }
    });
    // Discontinuities: a depth step between 4-neighbours larger than 2 % of the depth and than four
    // pixels' footprint at a 75-degree slope, or the edge of the master against the background.
    cv::Mat notEdge(m.h, m.w, CV_8U, cv::Scalar(255));
    const double footprint = double(m.scale) / view.fx;
    for (int j = 0; j < m.h; ++j)
        for (int i = 0; i < m.w; ++i) {
            const float z = m.depth[size_t(j) * size_t(m.w) + size_t(i)];
            auto step = [&](int ii, int jj) {
                if (ii < 0 || jj < 0 || ii >= m.w || jj >= m.h) return false;
                const float o = m.depth[size_t(jj) * size_t(m.w) + size_t(ii)];
                if (std::isinf(z) != std::isinf(o)) return true;
                if (std::isinf(z)) return false;
                const double zz = std::min(z, o);
                return std::abs(double(z) - o) > std::max(0.02 * zz, 4.0 * 3.73 * footprint * zz);
            };
            if (step(i + 1, j) || step(i, j + 1) || step(i - 1, j) || step(i, j - 1)) notEdge.at<std::uint8_t>(j, i) = 0;
        }
    cv::Mat dist;
    cv::distanceTransform(notEdge, dist, cv::DIST_L2, 3);
    m.edgePx.resize(m.depth.size());
    for (int j = 0; j < m.h; ++j)
        for (int i = 0; i < m.w; ++i)
            m.edgePx[size_t(j) * size_t(m.w) + size_t(i)] = std::uint8_t(std::min(255.0, double(dist.at<float>(j, i)) * m.scale));
    // The low-pass copy: box means of lowScale x lowScale pixels, in linear light.
    const int L = m.lowScale;
    m.lw = (view.width + L - 1) / L, m.lh = (view.height + L - 1) / L;
    m.low.assign(size_t(m.lw) * size_t(m.lh), glm::vec3(0.0f));
    for (int j = 0; j < m.lh; ++j)
        for (int i = 0; i < m.lw; ++i) {
            glm::vec3 sum(0.0f);
            int n = 0;
            for (int y = j * L; y < std::min(view.height, (j + 1) * L); ++y)
                for (int x = i * L; x < std::min(view.width, (i + 1) * L); ++x, ++n) {
                    const std::uint8_t* p = view.srgb.data() + (size_t(y) * size_t(view.width) + size_t(x)) * 3;
                    sum += glm::vec3(decodeSrgb8(p[0]), decodeSrgb8(p[1]), decodeSrgb8(p[2]));
                }
            m.low[size_t(j) * size_t(m.lw) + size_t(i)] = sum / float(std::max(n, 1));
        }
    return m;
}

glm::vec3 sampleLow(const ViewMaps& m, const glm::dvec2& px) {
    const double x = std::clamp(px.x / m.lowScale - 0.5, 0.0, double(m.lw - 1)), y = std::clamp(px.y / m.lowScale - 0.5, 0.0, double(m.lh - 1));
    const int x0 = std::min(int(x), m.lw - 1), y0 = std::min(int(y), m.lh - 1), x1 = std::min(x0 + 1, m.lw - 1), y1 = std::min(y0 + 1, m.lh - 1);
    const float fx = float(x - x0), fy = float(y - y0);
    auto at = [&](int i, int j) { return m.low[size_t(j) * size_t(m.lw) + size_t(i)]; };
    return (at(x0, y0) * (1 - fx) + at(x1, y0) * fx) * (1 - fy) + (at(x0, y1) * (1 - fx) + at(x1, y1) * fx) * fy;
}

bool visible(const PhotoView& view, const ViewMaps& m, const glm::dvec2& px, double z) {
    const double x = px.x / m.scale - 0.5, y = px.y / m.scale - 0.5;
    const int x0 = std::clamp(int(std::floor(x)), 0, m.w - 1), y0 = std::clamp(int(std::floor(y)), 0, m.h - 1);
    const int x1 = std::min(x0 + 1, m.w - 1), y1 = std::min(y0 + 1, m.h - 1);
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (const auto& [i, j] : {std::pair{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}}) {
        const float d = m.depth[size_t(j) * size_t(m.w) + size_t(i)];
        if (std::isinf(d)) continue;
        lo = std::min(lo, d), hi = std::max(hi, d);
    }
    if (std::isinf(lo)) return false;
    const double tol = 2.0 * m.scale * z / view.fx + 1e-4 * z;
    return z >= lo - tol && z <= hi + tol;
}

double edgeDistancePx(const ViewMaps& m, const glm::dvec2& px) {
    const int i = std::clamp(int(px.x / m.scale), 0, m.w - 1), j = std::clamp(int(px.y / m.scale), 0, m.h - 1);
    return m.edgePx[size_t(j) * size_t(m.w) + size_t(i)];
}

std::vector<float> sharpnessImage(const PhotoView& v) {
    cv::Mat lum(v.height, v.width, CV_32F);
    for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x) {
            const std::uint8_t* p = v.srgb.data() + (size_t(y) * size_t(v.width) + size_t(x)) * 3;
            lum.at<float>(y, x) = (0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2]) / 255.0f;
        }
    cv::Mat gx, gy;
    cv::Sobel(lum, gx, CV_32F, 1, 0, 3);
    cv::Sobel(lum, gy, CV_32F, 0, 1, 3);
    std::vector<float> out(size_t(v.width) * size_t(v.height));
    for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x) out[size_t(y) * size_t(v.width) + size_t(x)] = std::hypot(gx.at<float>(y, x), gy.at<float>(y, x));
    return out;
}

} // namespace vitrine::pipeline::texture::detail
