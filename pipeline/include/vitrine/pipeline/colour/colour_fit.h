#pragma once
// Camera-linear RGB -> CIE XYZ (D65) from a photographed ColorChecker (issue 8, "The fit").
//   [1] Finlayson, Mackiewicz & Hurlbert 2015, "Color Correction Using Root-Polynomial Regression",
//       IEEE TIP 24(5): the root-polynomial terms (their Eq. 9), exposure-invariant by construction.
//   [2] Hong, Luo & Rhodes 2001, "A study of digital camera colorimetric characterisation based on
//       polynomial modelling": the polynomial terms.
// Every model may first undo a tone curve: camera values are raised to a power fitted to the neutral
// ramp (white .. neutral 3.5), which takes out a phone's mid-tone lift or an encoding that is not
// quite the one assumed. Then it applies white-balance-and-exposure gains (a least-squares diagonal that maps the
// neutral patches onto their reference linear sRGB), then maps the expanded terms to XYZ with a
// 3 x n matrix. The matrix is fitted by least squares in XYZ and then refined (Levenberg-Marquardt)
// to minimise the sum of squared CIEDE2000 differences, the measure every report uses.
// The model is chosen by leave-one-out mean ΔE00, never by training error (more terms always fit
// the training patches better).
#include "vitrine/pipeline/colour/reference.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace vitrine::pipeline::colour {

enum class FitMethod {
    WhiteBalance, // gains only: camera RGB is taken to be linear sRGB after them
    Linear,       // 3 terms: r, g, b
    RootPoly2,    // 6 terms [1]
    RootPoly3,    // 13 terms [1]
    Poly2,        // 9 terms [2] (no constant: black stays black)
    Poly3,        // 19 terms [2]
};
inline constexpr std::array<FitMethod, 6> kAllFitMethods{FitMethod::WhiteBalance, FitMethod::Linear,
                                                         FitMethod::RootPoly2,    FitMethod::RootPoly3,
                                                         FitMethod::Poly2,        FitMethod::Poly3};

// "wb" | "linear" | "rootpoly2" | "rootpoly3" | "poly2" | "poly3"; "auto" gives nullopt (choose by LOO).
Result<std::optional<FitMethod>> parseFitMethod(const std::string& name);
std::string fitMethodName(FitMethod method);
int termCount(FitMethod method);

// A fitted correction. Pure data: copyable, serialised in the profile (colour_profile.h).
struct ColourModel {
    FitMethod method = FitMethod::Linear;
    double toneExponent = 1.0;           // camera value v -> max(v, 0)^toneExponent first (1: none)
    vitrine::colour::Vec3 gains{1, 1, 1}; // white balance and exposure, per camera channel
    std::vector<double> matrix;          // 3 x termCount(method), row-major: terms -> XYZ (D65, Y_white ~ 1)

    vitrine::colour::Vec3 toXyz(const vitrine::colour::Vec3& cameraRgb) const;
    vitrine::colour::Vec3 toLinearSrgb(const vitrine::colour::Vec3& cameraRgb) const;
    vitrine::colour::Vec3 toLabD50(const vitrine::colour::Vec3& cameraRgb) const;
    // toLinearSrgb over `count` interleaved RGB pixels, with the XYZ -> sRGB matrix folded into the
    // model's (the fast path of colour_apply); in and out may not overlap.
    void toLinearSrgb(const float* cameraRgb, float* linearSrgb, size_t count) const;
};

struct FitSettings {
    std::optional<FitMethod> method; // nullopt: the candidate with the lowest leave-one-out mean ΔE00
    std::vector<FitMethod> candidates{kAllFitMethods.begin(), kAllFitMethods.end()};
    bool refine = true;              // ΔE00 refinement after the least-squares fit
    // Tone-curve linearisation from the neutrals: nullopt tries both with and without, and leave-one-out
    // decides (as for the method); true or false forces it.
    std::optional<bool> tone;
};

struct MethodScore {
    FitMethod method = FitMethod::Linear;
    bool tone = false;                  // fitted with the tone-curve linearisation
    double trainMean = 0, trainMax = 0; // ΔE00 on the patches it was fitted to
    double looMean = 0, looMax = 0;     // ΔE00 of each patch predicted by a fit without it
    std::array<double, kPatchCount> looDe{}; // per patch; NaN for patches left out of the fit
};

struct FitResult {
    ColourModel model;                // the chosen method, fitted on every usable patch
    MethodScore score;                // its scores
    std::vector<MethodScore> scores;  // every method tried, in candidate order
};

// camera: per-patch camera-linear RGB; use: which patches take part (flagged ones do not).
// Errors: fewer than 12 usable patches, fewer usable patches than a method's terms + 2, a neutral
// patch missing (no white balance possible), or non-finite samples.
Result<FitResult> fitColourModel(const std::array<vitrine::colour::Vec3, kPatchCount>& camera,
                                 const std::array<bool, kPatchCount>& use, const ChartReference& reference,
                                 const FitSettings& settings = {});

// Fits one method on the patches in `use` (no LOO). Exposed for tests and the benchmark.
Result<ColourModel> fitOne(FitMethod method, const std::array<vitrine::colour::Vec3, kPatchCount>& camera,
                           const std::array<bool, kPatchCount>& use, const ChartReference& reference, bool refine,
                           bool tone = false);

} // namespace vitrine::pipeline::colour
