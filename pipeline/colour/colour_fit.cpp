#include "vitrine/pipeline/colour/colour_fit.h"

#include <Eigen/Dense>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vitrine::pipeline::colour {

using vitrine::colour::Vec3;
namespace vc = vitrine::colour;

Result<std::optional<FitMethod>> parseFitMethod(const std::string& name) {
    if (name == "auto") return std::optional<FitMethod>{};
    for (FitMethod m : kAllFitMethods)
        if (fitMethodName(m) == name) return std::optional<FitMethod>{m};
    return makeError("unknown fit method '" + name + "' (expected auto, wb, linear, rootpoly2, rootpoly3, poly2 or poly3)");
}

std::string fitMethodName(FitMethod m) {
    switch (m) {
    case FitMethod::WhiteBalance: return "wb";
    case FitMethod::Linear: return "linear";
    case FitMethod::RootPoly2: return "rootpoly2";
    case FitMethod::RootPoly3: return "rootpoly3";
    case FitMethod::Poly2: return "poly2";
    case FitMethod::Poly3: return "poly3";
    }
    return "?";
}

int termCount(FitMethod m) {
    switch (m) {
    case FitMethod::WhiteBalance:
    case FitMethod::Linear: return 3;
    case FitMethod::RootPoly2: return 6;
    case FitMethod::RootPoly3: return 13;
    case FitMethod::Poly2: return 9;
    case FitMethod::Poly3: return 19;
    }
    return 3;
}

namespace {

constexpr int kMaxTerms = 19;

// The term vector of each model. Root terms need non-negative input (noise can make a dark
// channel slightly negative); [1] Eq. 9 for degrees 2 and 3.
int expand(FitMethod m, const Vec3& c, double* t) {
    const double r = c[0], g = c[1], b = c[2];
    t[0] = r, t[1] = g, t[2] = b;
    if (m == FitMethod::WhiteBalance || m == FitMethod::Linear) return 3;
    if (m == FitMethod::RootPoly2 || m == FitMethod::RootPoly3) {
        const double R = std::max(r, 0.0), G = std::max(g, 0.0), B = std::max(b, 0.0);
        t[3] = std::sqrt(R * G), t[4] = std::sqrt(G * B), t[5] = std::sqrt(R * B);
        if (m == FitMethod::RootPoly2) return 6;
        t[6] = std::cbrt(R * G * G), t[7] = std::cbrt(G * B * B), t[8] = std::cbrt(R * B * B);
        t[9] = std::cbrt(G * R * R), t[10] = std::cbrt(B * G * G), t[11] = std::cbrt(B * R * R);
        t[12] = std::cbrt(R * G * B);
        return 13;
    }
    t[3] = r * r, t[4] = g * g, t[5] = b * b, t[6] = r * g, t[7] = g * b, t[8] = r * b;
    if (m == FitMethod::Poly2) return 9;
    t[9] = r * r * r, t[10] = g * g * g, t[11] = b * b * b;
    t[12] = r * g * g, t[13] = g * b * b, t[14] = r * b * b, t[15] = g * r * r, t[16] = b * g * g, t[17] = b * r * r;
    t[18] = r * g * b;
    return 19;
}

Vec3 linearise(const Vec3& cam, double e) {
    if (e == 1.0) return cam;
    return {std::pow(std::max(cam[0], 0.0), e), std::pow(std::max(cam[1], 0.0), e), std::pow(std::max(cam[2], 0.0), e)};
}

Vec3 applyMatrix(FitMethod m, const std::vector<double>& M, const Vec3& gains, double tone, const Vec3& camIn) {
    double t[kMaxTerms];
    const Vec3 cam = linearise(camIn, tone);
    const int n = expand(m, {cam[0] * gains[0], cam[1] * gains[1], cam[2] * gains[2]}, t);
    Vec3 out{0, 0, 0};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < n; ++j) out[i] += M[size_t(i) * n + j] * t[j];
    return out;
}

Vec3 xyzToLabD50(const Vec3& xyzD65) { return vc::linearSrgbToLabD50(vc::xyzToLinearSrgb(xyzD65)); }

// The IEC 61966-2-1 matrix, as the WhiteBalance model's fixed "fit".
std::vector<double> srgbToXyzMatrix() {
    std::vector<double> M(9);
    for (int j = 0; j < 3; ++j) {
        Vec3 e{0, 0, 0};
        e[j] = 1;
        const Vec3 col = vc::linearSrgbToXyz(e);
        for (int i = 0; i < 3; ++i) M[size_t(i) * 3 + j] = col[i];
    }
    return M;
}

struct Training {
    std::vector<Vec3> cam, labRef, xyzRef, srgbRef;
    std::vector<int> index;
};

Training gather(const std::array<Vec3, kPatchCount>& camera, const std::array<bool, kPatchCount>& use,
                const ChartReference& ref) {
    Training t;
    for (int k = 0; k < kPatchCount; ++k) {
        if (!use[k]) continue;
        t.cam.push_back(camera[k]);
        t.labRef.push_back(ref.labD50[k]);
        t.srgbRef.push_back(vc::labD50ToLinearSrgb(ref.labD50[k]));
        t.xyzRef.push_back(vc::linearSrgbToXyz(t.srgbRef.back()));
        t.index.push_back(k);
    }
    return t;
}

// Levenberg-Marquardt (Madsen, Nielsen & Tingleff 2004, §3.2, Nielsen's damping update) on the
// residuals ΔE00_i, forward-difference Jacobian. Small problems (<= 57 unknowns, <= 24 residuals).
void refineDe00(ColourModel& model, const Training& t) {
    const int n = termCount(model.method), p = 3 * n, N = int(t.cam.size());
    std::vector<double> termsCache(size_t(N) * n);
    for (int i = 0; i < N; ++i)
        expand(model.method, {t.cam[i][0] * model.gains[0], t.cam[i][1] * model.gains[1], t.cam[i][2] * model.gains[2]},
               &termsCache[size_t(i) * n]);
    auto residuals = [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
        for (int i = 0; i < N; ++i) {
            Vec3 xyz{0, 0, 0};
            for (int a = 0; a < 3; ++a)
                for (int j = 0; j < n; ++j) xyz[a] += x[a * n + j] * termsCache[size_t(i) * n + j];
            r[i] = vc::deltaE2000(xyzToLabD50(xyz), t.labRef[i]);
        }
    };
    Eigen::VectorXd x(p), r(N), rNew(N), xNew(p);
    for (int i = 0; i < p; ++i) x[i] = model.matrix[i];
    residuals(x, r);
    double cost = r.squaredNorm(), mu = -1, nu = 2;
    Eigen::MatrixXd J(N, p);
    for (int iter = 0; iter < 30; ++iter) {
        for (int j = 0; j < p; ++j) {
            const double h = 1e-7 * std::max(1.0, std::abs(x[j]));
            xNew = x;
            xNew[j] += h;
            residuals(xNew, rNew);
            J.col(j) = (rNew - r) / h;
        }
        const Eigen::MatrixXd A = J.transpose() * J;
        const Eigen::VectorXd g = J.transpose() * r;
        if (mu < 0) mu = 1e-3 * std::max(1e-12, A.diagonal().maxCoeff());
        bool improved = false;
        for (int tries = 0; tries < 12 && !improved; ++tries) {
            Eigen::MatrixXd Ad = A;
            Ad.diagonal().array() += mu;
            const Eigen::VectorXd dx = Ad.ldlt().solve(-g);
            xNew = x + dx;
            residuals(xNew, rNew);
            const double newCost = rNew.squaredNorm();
            const double predicted = dx.dot(mu * dx - g); // L(0) - L(dx), times 2
            if (std::isfinite(newCost) && newCost < cost) {
                const double rho = predicted > 0 ? (cost - newCost) / predicted : 0;
                mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2 * rho - 1, 3));
                nu = 2;
                const bool tiny = cost - newCost < 1e-5 * cost;
                x = xNew, r = rNew, cost = newCost;
                improved = true;
                if (tiny) iter = 1 << 20;
            } else {
                mu *= nu, nu *= 2;
            }
        }
        if (!improved) break;
    }
    for (int i = 0; i < p; ++i) model.matrix[i] = x[i];
}

// The tone exponent: the slope of log Y(reference) against log mean camera value over the neutral
// patches white .. neutral 3.5 (a power law through the ramp; the gains then fix the scale).
double fitToneExponent(const Training& t) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (size_t i = 0; i < t.cam.size(); ++i) {
        if (t.index[i] < kWhitePatch || t.index[i] >= kBlackPatch) continue;
        const double c = (t.cam[i][0] + t.cam[i][1] + t.cam[i][2]) / 3.0;
        if (!(c > 0) || !(t.xyzRef[i][1] > 0)) continue;
        const double x = std::log(c), y = std::log(t.xyzRef[i][1]);
        sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
    }
    if (n < 3) return 1.0;
    const double d = n * sxx - sx * sx;
    if (!(d > 1e-12)) return 1.0;
    return std::clamp((n * sxy - sx * sy) / d, 0.4, 2.5);
}

Result<ColourModel> fitTraining(FitMethod method, Training t, bool refine, bool tone) {
    const int N = int(t.cam.size());
    ColourModel model;
    model.method = method;
    if (tone) {
        model.toneExponent = fitToneExponent(t);
        for (auto& c : t.cam) c = linearise(c, model.toneExponent);
    }
    // White balance and exposure from the neutral patches white .. neutral 3.5 (black is too noisy).
    double num[3] = {0, 0, 0}, den[3] = {0, 0, 0};
    int neutrals = 0;
    for (int i = 0; i < N; ++i) {
        if (t.index[i] < kWhitePatch || t.index[i] >= kBlackPatch) continue;
        ++neutrals;
        for (int c = 0; c < 3; ++c) num[c] += t.srgbRef[i][c] * t.cam[i][c], den[c] += t.cam[i][c] * t.cam[i][c];
    }
    if (neutrals < 2) return makeError("colour fit: fewer than two usable neutral patches (white .. neutral 3.5)");
    for (int c = 0; c < 3; ++c) {
        if (!(den[c] > 0)) return makeError("colour fit: camera channel " + std::to_string(c) + " is black on the neutrals");
        model.gains[c] = num[c] / den[c];
    }
    if (method == FitMethod::WhiteBalance) {
        model.matrix = srgbToXyzMatrix();
        return model;
    }
    const int n = termCount(method);
    if (N < n + 2)
        return makeError("colour fit: " + fitMethodName(method) + " needs at least " + std::to_string(n + 2) +
                         " usable patches, " + std::to_string(N) + " given");
    // Weighted least squares in XYZ; the weight Y^(-1/3) approximates L*'s compression (a ΔY on a
    // dark patch is a larger ΔL* than on a light one) so the start is perceptually sensible.
    Eigen::MatrixXd A(N, n), B(N, 3);
    double terms[kMaxTerms];
    for (int i = 0; i < N; ++i) {
        expand(method, {t.cam[i][0] * model.gains[0], t.cam[i][1] * model.gains[1], t.cam[i][2] * model.gains[2]}, terms);
        const double w = 1.0 / std::cbrt(std::max(t.xyzRef[i][1], 0.01));
        for (int j = 0; j < n; ++j) A(i, j) = w * terms[j];
        for (int c = 0; c < 3; ++c) B(i, c) = w * t.xyzRef[i][c];
    }
    Eigen::MatrixXd AtA = A.transpose() * A;
    AtA.diagonal().array() += 1e-9 * AtA.diagonal().maxCoeff(); // a whisper of ridge: collinear terms
    const Eigen::MatrixXd X = AtA.ldlt().solve(A.transpose() * B); // n x 3
    model.matrix.assign(size_t(3) * n, 0.0);
    for (int c = 0; c < 3; ++c)
        for (int j = 0; j < n; ++j) model.matrix[size_t(c) * n + j] = X(j, c);
    for (double v : model.matrix)
        if (!std::isfinite(v)) return makeError("colour fit: " + fitMethodName(method) + " is singular on these patches");
    if (refine) refineDe00(model, t);
    return model;
}

} // namespace

Vec3 ColourModel::toXyz(const Vec3& cam) const { return applyMatrix(method, matrix, gains, toneExponent, cam); }
Vec3 ColourModel::toLinearSrgb(const Vec3& cam) const { return vc::xyzToLinearSrgb(toXyz(cam)); }
Vec3 ColourModel::toLabD50(const Vec3& cam) const { return xyzToLabD50(toXyz(cam)); }

void ColourModel::toLinearSrgb(const float* in, float* out, size_t count) const {
    const int n = termCount(method);
    // C = M(XYZ -> linear sRGB) * matrix, so that each pixel costs one 3 x n product.
    double C[3 * kMaxTerms];
    for (int j = 0; j < n; ++j) {
        const Vec3 col{matrix[size_t(j)], matrix[size_t(n) + j], matrix[size_t(2 * n) + j]};
        const Vec3 s = vc::xyzToLinearSrgb(col);
        for (int i = 0; i < 3; ++i) C[i * n + j] = s[i];
    }
    double t[kMaxTerms];
    for (size_t p = 0; p < count; ++p) {
        const Vec3 cam = linearise({in[3 * p], in[3 * p + 1], in[3 * p + 2]}, toneExponent);
        expand(method, {cam[0] * gains[0], cam[1] * gains[1], cam[2] * gains[2]}, t);
        for (int i = 0; i < 3; ++i) {
            double v = 0;
            for (int j = 0; j < n; ++j) v += C[i * n + j] * t[j];
            out[3 * p + i] = float(v);
        }
    }
}

Result<ColourModel> fitOne(FitMethod method, const std::array<Vec3, kPatchCount>& camera,
                           const std::array<bool, kPatchCount>& use, const ChartReference& reference, bool refine,
                           bool tone) {
    for (int k = 0; k < kPatchCount; ++k)
        for (double v : camera[k])
            if (use[k] && !std::isfinite(v)) return makeError("colour fit: patch " + std::to_string(k + 1) + " is not finite");
    return fitTraining(method, gather(camera, use, reference), refine, tone);
}

Result<FitResult> fitColourModel(const std::array<Vec3, kPatchCount>& camera, const std::array<bool, kPatchCount>& use,
                                 const ChartReference& reference, const FitSettings& settings) {
    const int usable = int(std::count(use.begin(), use.end(), true));
    if (usable < 12)
        return makeError("colour fit: only " + std::to_string(usable) +
                         " usable patches (the others are saturated or show glare); at least 12 are needed");
    std::vector<FitMethod> methods = settings.method ? std::vector<FitMethod>{*settings.method} : settings.candidates;
    if (methods.empty()) return makeError("colour fit: no candidate methods");
    FitResult result;
    std::vector<bool> tones = settings.tone ? std::vector<bool>{*settings.tone} : std::vector<bool>{false, true};
    for (bool tone : tones)
    for (FitMethod m : methods) {
        // Methods with too many terms for the usable patches are skipped under auto, an error otherwise.
        if (m != FitMethod::WhiteBalance && usable - 1 < termCount(m) + 2) {
            if (settings.method)
                return makeError("colour fit: " + fitMethodName(m) + " needs at least " + std::to_string(termCount(m) + 3) +
                                 " usable patches for leave-one-out, " + std::to_string(usable) + " given");
            continue;
        }
        MethodScore s;
        s.method = m;
        s.tone = tone;
        s.looDe.fill(std::numeric_limits<double>::quiet_NaN());
        auto full = fitOne(m, camera, use, reference, settings.refine, tone);
        if (!full) return full.error();
        // The 24 leave-one-out fits are independent: run them in parallel.
        std::array<std::optional<Error>, kPatchCount> errors;
        tbb::parallel_for(0, kPatchCount, [&](int k) {
            if (!use[k]) return;
            auto without = use;
            without[k] = false;
            auto loo = fitOne(m, camera, without, reference, settings.refine, tone);
            if (!loo) errors[k] = loo.error();
            else s.looDe[k] = vc::deltaE2000(loo->toLabD50(camera[k]), reference.labD50[k]);
        });
        for (const auto& e : errors)
            if (e) return *e;
        int count = 0;
        for (int k = 0; k < kPatchCount; ++k) {
            if (!use[k]) continue;
            const double de = vc::deltaE2000(full->toLabD50(camera[k]), reference.labD50[k]);
            s.trainMean += de, s.trainMax = std::max(s.trainMax, de), ++count;
            s.looMean += s.looDe[k], s.looMax = std::max(s.looMax, s.looDe[k]);
        }
        s.trainMean /= count, s.looMean /= count;
        result.scores.push_back(s);
        if (result.scores.size() == 1 || s.looMean < result.score.looMean) {
            result.score = s;
            result.model = std::move(full.value());
        }
    }
    if (result.scores.empty()) return makeError("colour fit: no method has few enough terms for the usable patches");
    return result;
}

} // namespace vitrine::pipeline::colour
