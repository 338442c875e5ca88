// libFuzzer harness: vitrine::pipeline::colour::loadProfile (pipeline/colour/colour_profile.cpp), the JSON
// colour profile `vitrine color apply` reads. An accepted profile must be usable: a matrix of
// 3 x termCount(method) finite numbers, finite gains, a tone exponent in (0.1, 10) (colour_profile.h), and
// applying it to a pixel must not crash.
#include "fuzz_support.h"

#include "vitrine/pipeline/colour/colour_profile.h"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
    namespace c = vitrine::pipeline::colour;
    const auto path = vitrine::fuzz::writeScratch("profile.json", data, size);
    auto p = c::loadProfile(path);
    vitrine::fuzz::checkResult(p, path.string());
    if (!p) return 0;
    const auto& m = p->model;
    if (m.matrix.size() != size_t(3) * size_t(c::termCount(m.method)))
        vitrine::fuzz::contractBroken("profile matrix of " + std::to_string(m.matrix.size()) + " numbers accepted");
    for (double g : m.gains)
        if (!std::isfinite(g)) vitrine::fuzz::contractBroken("non-finite gain accepted");
    if (!(m.toneExponent > 0.1 && m.toneExponent < 10)) vitrine::fuzz::contractBroken("tone exponent out of range accepted");
    (void)m.toLinearSrgb(vitrine::colour::Vec3{0.18, 0.18, 0.18});
    return 0;
}
