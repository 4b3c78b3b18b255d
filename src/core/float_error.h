// Bounds on floating-point rounding error (pbrt-v4, section 6.8): gamma(n) bounds the
// relative error of n successive float operations, (n eps) / (1 - n eps) with eps half
// the float's machine epsilon. Shapes use them to bound the error of the points they
// compute (SurfaceHit::pError), and rays leave a surface from beyond that bound
// (core/interaction.h), so they neither hit the surface again nor skip what touches it.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include "core/vector.h"

namespace musa {

constexpr float kMachineEpsilon = std::numeric_limits<float>::epsilon() * 0.5f;

constexpr float gamma(int n) { return (n * kMachineEpsilon) / (1 - n * kMachineEpsilon); }

/// The next float above v (toward +infinity), and below it; infinities stay. (By their
/// bits, inline: std::nextafter is a library call, and rays are spawned by the million.)
inline float nextFloatUp(float v) {
    if (std::isinf(v) && v > 0) return v;
    if (v == -0.0f) v = 0.0f;
    uint32_t bits = std::bit_cast<uint32_t>(v);
    bits += v >= 0 ? 1 : -1;
    return std::bit_cast<float>(bits);
}
inline float nextFloatDown(float v) {
    if (std::isinf(v) && v < 0) return v;
    if (v == 0.0f) v = -0.0f;
    uint32_t bits = std::bit_cast<uint32_t>(v);
    bits += v > 0 ? -1 : 1;
    return std::bit_cast<float>(bits);
}

}  // namespace musa
