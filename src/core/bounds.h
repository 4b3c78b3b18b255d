// An axis-aligned box: empty until a point is added (lo above hi).
#pragma once
#include <cmath>
#include "core/vector.h"

namespace musa {

struct Bounds3 {
    Vec3f lo{INFINITY}, hi{-INFINITY};
    void expand(const Vec3f &p) { lo = min(lo, p); hi = max(hi, p); }
    void expand(const Bounds3 &b) { lo = min(lo, b.lo); hi = max(hi, b.hi); }
    bool valid() const { return lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z; }
    Vec3f centre() const { return (lo + hi) * 0.5f; }
};

}  // namespace musa
