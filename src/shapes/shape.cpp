#include "shapes/shape.h"

namespace musa {

float Shape::sampleToward(const Vec3f &ref, Vec2f u, float uc, SurfaceHit &pt) const {
    float pdfA = sampleArea(u, uc, pt);
    if (!(pdfA > 0)) return 0;
    Vec3f d = pt.p - ref;
    float d2 = lengthSquared(d);
    if (!(d2 > 0)) return 0;
    // pdfA d^2 / cos with cos = |ng . d| / dist: one square root and one division, and the
    // grazing test does not wait for a division.
    float dist = std::sqrt(d2), nd = absDot(pt.ng, d);
    if (!(nd > 1e-7f * dist)) return 0;
    return pdfA * d2 * dist / nd;
}

float Shape::pdfToward(const Vec3f &ref, const SurfaceHit &pt) const {
    Vec3f d = pt.p - ref;
    float d2 = lengthSquared(d);
    if (!(d2 > 0)) return 0;
    float dist = std::sqrt(d2), nd = absDot(pt.ng, d);  // as sampleToward computes it
    if (!(nd > 1e-7f * dist)) return 0;
    return pdfArea(pt) * d2 * dist / nd;
}

}  // namespace musa
