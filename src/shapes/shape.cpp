#include "shapes/shape.h"

namespace musa {

// (cos = |ng . d| / dist: one square root and one division, and the grazing test does not
// wait for the division.)
float areaToSolidAngle(float pdfA, const Vec3f &ref, const SurfaceHit &pt) {
    Vec3f d = pt.p - ref;
    float d2 = lengthSquared(d);
    if (!(d2 > 0)) return 0;
    float dist = std::sqrt(d2), nd = absDot(pt.ng, d);
    if (!(nd > 1e-7f * dist)) return 0;
    return pdfA * d2 * dist / nd;
}

float Shape::sampleToward(const LightContext &at, Vec2f u, float uc, SurfaceHit &pt) const {
    float pdfA = sampleArea(u, uc, pt);
    return pdfA > 0 ? areaToSolidAngle(pdfA, at.p, pt) : 0;
}

float Shape::pdfToward(const LightContext &at, const SurfaceHit &pt) const {
    return areaToSolidAngle(pdfArea(pt), at.p, pt);
}

}  // namespace musa
