// Geometric consistency between views (docs/mvs.md, "Geometric consistency"), after [3] §4.3: a
// reference point is projected into a source, lifted with the source's own depth there, and projected
// back; the distance to the starting pixel is the forward-backward reprojection error.
#include "mvs_internal.h"

#include <algorithm>
#include <cmath>

namespace vitrine::pipeline::mvs::detail {

namespace {

// The source point seen at the projection of X (source frame), or false when there is none. The depth
// is the nearest pixel's, lifted along the exact projected ray, so the error measures depth disagreement
// and not the rounding to a pixel.
bool sourcePoint(const Pair& pair, const std::vector<float>& srcDepth, V3 X, V3& Xs, V3& Ys) {
    const WorkView& src = *pair.src;
    Xs = pair.rot * X + pair.trans;
    if (!(Xs.z > 0)) return false;
    const float us = src.fx * Xs.x / Xs.z + src.cx, vs = src.fy * Xs.y / Xs.z + src.cy;
    const int ui = int(std::lround(us)), vi = int(std::lround(vs));
    if (ui < 0 || vi < 0 || ui >= src.width || vi >= src.height) return false;
    const float zs = srcDepth[size_t(vi) * size_t(src.width) + size_t(ui)];
    if (!(zs > 0)) return false;
    Ys = zs * src.ray(us, vs);
    return true;
}

} // namespace

float reprojectionError(const WorkView& ref, const Pair& pair, const std::vector<float>& srcDepth, V3 X, float px, float py,
                        float maxError) {
    V3 Xs, Ys;
    if (!sourcePoint(pair, srcDepth, X, Xs, Ys)) return maxError;
    const V3 Y = pair.rot.transposeTimes(Ys - pair.trans);
    if (!(Y.z > 0)) return maxError;
    const float dx = ref.fx * Y.x / Y.z + ref.cx - px, dy = ref.fy * Y.y / Y.z + ref.cy - py;
    return std::min(maxError, std::sqrt(dx * dx + dy * dy));
}

int consistentViews(const WorkView& ref, const std::vector<Pair>& pairs, const std::vector<const std::vector<float>*>& srcDepths,
                    const PlaneMap& map, int x, int y, const MvsSettings& s) {
    const size_t i = size_t(y) * size_t(map.width) + size_t(x);
    const float depth = map.depth[i];
    if (!(depth > 0)) return 0;
    const V3 X = depth * ref.ray(float(x), float(y));
    const float cosMaxAngle = std::cos(s.filterMinTriangulationAngleDeg * float(M_PI / 180.0));
    int count = 0;
    for (size_t k = 0; k < pairs.size(); ++k) {
        const Pair& pair = pairs[k];
        V3 Xs, Ys;
        if (!sourcePoint(pair, *srcDepths[k], X, Xs, Ys)) continue;
        if (std::abs(Ys.z - Xs.z) > s.filterMaxRelativeDepthDiff * Xs.z) continue;
        const V3 Y = pair.rot.transposeTimes(Ys - pair.trans);
        if (!(Y.z > 0)) continue;
        const float dx = ref.fx * Y.x / Y.z + ref.cx - float(x), dy = ref.fy * Y.y / Y.z + ref.cy - float(y);
        if (dx * dx + dy * dy > s.filterMaxReprojectionError * s.filterMaxReprojectionError) continue;
        // Triangulation angle at X between the two camera centres (the reference's is the origin).
        const V3 a = normalized(X), b = normalized(X - pair.srcCentreInRef);
        if (dot(a, b) > cosMaxAngle) continue;
        ++count;
    }
    return count;
}

} // namespace vitrine::pipeline::mvs::detail
