#include "vitrine/pipeline/master/scale_align.h"

#include "vitrine/pipeline/master/aabb_tree.h"

#include <Eigen/Dense>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace vitrine::pipeline::master {

Result<std::vector<TargetPoint>> readTargets(const std::filesystem::path& path) {
    std::ifstream f(path);
    if (!f) return makeError(path.string() + ": cannot open target file");
    std::vector<TargetPoint> out;
    std::map<std::string, int> seen;
    std::string line;
    int lineNo = 0;
    while (std::getline(f, line)) {
        ++lineNo;
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        std::istringstream in(line);
        std::string id, xs[3];
        if (!(in >> id)) continue;
        auto bad = [&](const std::string& what) { return makeError(path.string() + " line " + std::to_string(lineNo) + ": " + what); };
        TargetPoint t;
        t.id = id;
        for (int k = 0; k < 3; ++k) {
            if (!(in >> xs[k])) return bad("expected 'id x y z'");
            double v = 0;
            auto [p, ec] = std::from_chars(xs[k].data(), xs[k].data() + xs[k].size(), v);
            if (ec != std::errc() || p != xs[k].data() + xs[k].size() || !std::isfinite(v)) return bad("'" + xs[k] + "' is not a finite number");
            t.p[k] = v;
        }
        std::string extra;
        if (in >> extra) return bad("unexpected '" + extra + "' after 'id x y z'");
        if (seen.count(id)) return bad("target '" + id + "' appears twice");
        seen[id] = 1;
        out.push_back(t);
    }
    if (out.empty()) return makeError(path.string() + ": no targets");
    return out;
}

Result<Similarity> umeyama(const std::vector<glm::dvec3>& src, const std::vector<glm::dvec3>& dst, bool withScale) {
    const size_t n = src.size();
    if (n < 3 || dst.size() != n) return makeError("similarity: needs at least 3 point pairs");
    Eigen::Vector3d ms = Eigen::Vector3d::Zero(), md = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < n; ++i) {
        ms += Eigen::Vector3d(src[i].x, src[i].y, src[i].z);
        md += Eigen::Vector3d(dst[i].x, dst[i].y, dst[i].z);
    }
    ms /= double(n);
    md /= double(n);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    double varS = 0;
    for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3d s = Eigen::Vector3d(src[i].x, src[i].y, src[i].z) - ms, d = Eigen::Vector3d(dst[i].x, dst[i].y, dst[i].z) - md;
        cov += d * s.transpose();
        varS += s.squaredNorm();
    }
    cov /= double(n);
    varS /= double(n);
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d sv = svd.singularValues();
    if (!(sv(1) > 1e-12 * std::max(sv(0), 1e-300))) return makeError("similarity: the points are collinear");
    Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
    if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2, 2) = -1; // Umeyama eq. 39: no reflection
    const Eigen::Matrix3d R = svd.matrixU() * S * svd.matrixV().transpose();
    const double c = withScale ? (sv.asDiagonal() * S).trace() / varS : 1.0; // eq. 42
    const Eigen::Vector3d t = md - c * R * ms;                             // eq. 41
    Similarity out;
    out.scale = c;
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) out.rotation[k][r] = R(r, k); // glm is column-major
    out.translation = {t(0), t(1), t(2)};
    return out;
}

Result<Similarity> icpPointToPlane(const TriMesh& moving, const TriMesh& reference, const IcpSettings& s, IcpReport* report) {
    if (moving.positions.empty() || reference.faces.empty()) return makeError("ICP: empty mesh");
    const AabbTree tree(reference);
    const double D = bounds(reference).diagonal();
    const double maxPair = s.maxPairDistance > 0 ? s.maxPairDistance : 0.05 * D;
    std::vector<glm::dvec3> faceNormal(reference.faces.size());
    for (size_t i = 0; i < reference.faces.size(); ++i) {
        const auto& f = reference.faces[i];
        const glm::dvec3 n = glm::cross(reference.positions[f[1]] - reference.positions[f[0]], reference.positions[f[2]] - reference.positions[f[0]]);
        const double l = glm::length(n);
        faceNormal[i] = l > 0 ? n / l : glm::dvec3(0, 0, 1);
    }
    const size_t step = std::max<size_t>(1, moving.positions.size() / std::max<size_t>(s.samples, 1));
    Similarity total;
    IcpReport r;
    auto residual = [&](const Similarity& T, size_t* pairs) {
        double sum = 0;
        size_t n = 0;
        for (size_t i = 0; i < moving.positions.size(); i += step) {
            const glm::dvec3 p = T.apply(moving.positions[i]);
            const ClosestPoint c = tree.closest(p, maxPair * maxPair);
            if (c.distance2 > maxPair * maxPair) continue;
            const double d = glm::dot(p - c.point, faceNormal[c.face]);
            sum += d * d;
            ++n;
        }
        if (pairs) *pairs = n;
        return n ? std::sqrt(sum / double(n)) : 0.0;
    };
    size_t pairs = 0;
    r.rmsBefore = residual(total, &pairs);
    if (pairs < 6) return makeError("ICP: fewer than 6 point pairs within " + std::to_string(maxPair) + " mm of the reference");
    for (int it = 0; it < s.iterations; ++it) {
        Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
        Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
        size_t n = 0;
        for (size_t i = 0; i < moving.positions.size(); i += step) {
            const glm::dvec3 p = total.apply(moving.positions[i]);
            const ClosestPoint c = tree.closest(p, maxPair * maxPair);
            if (c.distance2 > maxPair * maxPair) continue;
            const glm::dvec3 nn = faceNormal[c.face], cr = glm::cross(p, nn);
            Eigen::Matrix<double, 6, 1> row;
            row << cr.x, cr.y, cr.z, nn.x, nn.y, nn.z;
            A += row * row.transpose();
            b += row * glm::dot(c.point - p, nn); // Low 2004 eq. 8
            ++n;
        }
        if (n < 6) break;
        const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(b);
        if (!x.allFinite()) break;
        // Exact rotation from the small angles (R = Rz Ry Rx), applied after the current transform.
        const double ax = x(0), ay = x(1), az = x(2);
        const glm::dmat3 Rx(1, 0, 0, 0, std::cos(ax), std::sin(ax), 0, -std::sin(ax), std::cos(ax));
        const glm::dmat3 Ry(std::cos(ay), 0, -std::sin(ay), 0, 1, 0, std::sin(ay), 0, std::cos(ay));
        const glm::dmat3 Rz(std::cos(az), std::sin(az), 0, -std::sin(az), std::cos(az), 0, 0, 0, 1);
        const glm::dmat3 dR = Rz * Ry * Rx;
        const glm::dvec3 dt(x(3), x(4), x(5));
        total.rotation = dR * total.rotation;
        total.translation = dR * total.translation + dt;
        r.iterations = it + 1;
        r.pairs = n;
        if (std::sqrt(ax * ax + ay * ay + az * az) * D + glm::length(dt) < s.convergence * D) break;
    }
    r.rmsAfter = residual(total, &r.pairs);
    if (report) *report = r;
    return total;
}

Result<ScaleReport> scaleAndAlign(TriMesh& mesh, const ScaleSettings& s) {
    ScaleReport r;
    auto applyAll = [&](const Similarity& T) {
        for (auto& p : mesh.positions) p = T.apply(p);
        if (T.scale * glm::determinant(T.rotation) < 0)
            for (auto& f : mesh.faces) std::swap(f[1], f[2]);
        Similarity t;
        t.scale = T.scale * r.total.scale;
        t.rotation = T.rotation * r.total.rotation;
        t.translation = T.scale * (T.rotation * r.total.translation) + T.translation;
        r.total = t;
    };
    // 1. Marker pairs.
    if (!s.markers.empty()) {
        std::vector<double> measured;
        double sumRatio = 0;
        for (size_t i = 0; i < s.markers.size(); ++i) {
            const MarkerPair& m = s.markers[i];
            glm::dvec3 a = m.a, b = m.b;
            if (m.vertexA || m.vertexB) {
                if (!m.vertexA || !m.vertexB || *m.vertexA >= mesh.positions.size() || *m.vertexB >= mesh.positions.size())
                    return makeError("scale: marker pair " + std::to_string(i + 1) + ": vertex id out of range (" + std::to_string(mesh.positions.size()) + " vertices)");
                a = mesh.positions[*m.vertexA];
                b = mesh.positions[*m.vertexB];
            }
            const double d = glm::length(b - a);
            if (!(m.knownMm > 0) || !std::isfinite(m.knownMm)) return makeError("scale: marker pair " + std::to_string(i + 1) + ": known distance must be positive");
            if (!(d > 0) || !std::isfinite(d)) return makeError("scale: marker pair " + std::to_string(i + 1) + ": the two points coincide");
            measured.push_back(d);
            sumRatio += m.knownMm / d;
        }
        r.markerScale = sumRatio / double(s.markers.size());
        Similarity T;
        T.scale = r.markerScale;
        applyAll(T);
        for (size_t i = 0; i < s.markers.size(); ++i)
            r.markers.push_back({measured[i] * r.markerScale, s.markers[i].knownMm, measured[i] * r.markerScale - s.markers[i].knownMm});
    }
    // 2. Coded targets.
    if (!s.targets.empty() || !s.meshTargets.empty()) {
        std::map<std::string, glm::dvec3> ref;
        for (auto& t : s.targets) ref[t.id] = t.p;
        std::vector<glm::dvec3> src, dst;
        std::vector<std::string> ids;
        for (auto& t : s.meshTargets) {
            auto it = ref.find(t.id);
            if (it == ref.end()) continue;
            src.push_back(r.total.apply(t.p)); // measured on the scan, in the current frame
            dst.push_back(it->second);
            ids.push_back(t.id);
        }
        if (src.size() < 3) return makeError("targets: only " + std::to_string(src.size()) + " target ids match between the reference and the scan (3 needed)");
        auto T = umeyama(src, dst, true);
        if (!T) return makeError("targets: " + T.message());
        r.targetsUsed = true;
        r.targetTransform = *T;
        double sum2 = 0;
        for (size_t i = 0; i < src.size(); ++i) {
            const double e = glm::length(T->apply(src[i]) - dst[i]);
            r.targets.push_back({ids[i], e});
            sum2 += e * e;
        }
        r.targetRms = std::sqrt(sum2 / double(src.size()));
        applyAll(*T);
    }
    // 3. ICP.
    if (s.reference) {
        IcpReport ir;
        auto T = icpPointToPlane(mesh, *s.reference, s.icp, &ir);
        if (!T) return T.error();
        r.icpUsed = true;
        r.icp = ir;
        applyAll(*T);
    }
    return r;
}

} // namespace vitrine::pipeline::master
