#pragma once
// Checked conversions of untrusted numbers (file contents, command-line values). Converting a double
// that is NaN, infinite or outside the target integer type's range is undefined behaviour (C++20
// [conv.fpint]), so every such value goes through checkedInt, which refuses it with a message, and
// every size computed from untrusted counts goes through checkedMul/checkedAdd, which refuse a wrap.
#include "vitrine/result.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

namespace vitrine {

// A number as a message shows it: "1e+20", "0.5", "7".
inline std::string formatNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

// `v` as an integer in [lo, hi]; an error "WHAT: V is not an integer in [LO, HI]" otherwise (NaN, an
// infinity, a fraction or a value out of range). The bounds must lie within +-2^53, where every integer
// is exactly a double, so the comparisons below are exact and the final cast is defined.
template <typename Int>
Result<Int> checkedInt(double v, Int lo, Int hi, std::string_view what) {
    static_assert(std::is_integral_v<Int>);
    constexpr double kExact = 9007199254740992.0; // 2^53
    const double l = std::max(double(lo), -kExact), h = std::min(double(hi), kExact);
    if (!std::isfinite(v) || v != std::trunc(v) || v < l || v > h)
        return makeError(std::string(what) + ": " + formatNumber(v) + " is not an integer in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "]");
    return Int(v);
}

// out = a * b or a + b for sizes; false (and out unspecified) when the result would wrap.
inline bool checkedMul(size_t a, size_t b, size_t& out) { return !__builtin_mul_overflow(a, b, &out); }
inline bool checkedAdd(size_t a, size_t b, size_t& out) { return !__builtin_add_overflow(a, b, &out); }

} // namespace vitrine
