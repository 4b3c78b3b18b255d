// The point a light is chosen for (pbrt-v4's LightSampleContext): its position and, on a
// surface, its geometric normal (unit, either orientation), whose cosine to a light lowers
// the share of lights near the surface's horizon; zero in a medium, where every direction
// counts alike.
#pragma once
#include "core/vector.h"

namespace musa {

struct LightContext {
    Vec3f p;
    Vec3f n;
    /// (Implicit from a point alone: a point in a medium.)
    LightContext(const Vec3f &point, const Vec3f &normal = Vec3f(0)) : p(point), n(normal) {}
};

}  // namespace musa
