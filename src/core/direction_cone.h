// A cone of directions: every unit vector within the angle acos(cosTheta) of the axis w.
// Empty (cosTheta = +inf), the whole sphere (cosTheta = -1), or in between. The union of
// two is the smallest cone around both (pbrt-v4's DirectionCone::Union).
#pragma once
#include <cmath>
#include "core/vector.h"

namespace musa {

struct DirectionCone {
    Vec3f w{0, 0, 1};
    float cosTheta = INFINITY;

    static DirectionCone all() { return {Vec3f(0, 0, 1), -1}; }
    static DirectionCone of(const Vec3f &dir) { return {dir, 1}; }
    bool empty() const { return cosTheta == INFINITY; }
    bool isAll() const { return cosTheta <= -1; }
    static DirectionCone unite(const DirectionCone &a, const DirectionCone &b);
};

}  // namespace musa
