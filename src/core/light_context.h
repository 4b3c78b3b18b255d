// The point a light is chosen for (pbrt-v4's LightSampleContext): its position and, on a
// surface, its geometric normal (unit, either orientation), whose cosine to a light lowers
// the share of lights near the surface's horizon; zero in a medium, where every direction
// counts alike.
//
// allowIncompletePdf (pbrt-v4's flag of that name): the caller combines the light sample by
// MIS with a BSDF or phase-function sample that covers every direction it scatters into, so
// a light may leave directions it lights to that other sample (MIS compensation, Karlik et
// al. 2019: an environment map then samples only what is brighter than its mean). Sampling
// and the pdf of the same point must be asked with the same flag.
#pragma once
#include "core/vector.h"

namespace musa {

struct LightContext {
    Vec3f p;
    Vec3f n;
    bool allowIncompletePdf = false;
    /// (Implicit from a point alone: a point in a medium.)
    LightContext(const Vec3f &point, const Vec3f &normal = Vec3f(0), bool incomplete = false)
        : p(point), n(normal), allowIncompletePdf(incomplete) {}
};

}  // namespace musa
