#include "shapes/shape.h"

namespace musa {

float Shape::sampleToward(const Vec3f &ref, Vec2f u, float uc, SurfaceHit &pt) const {
    float pdfA = sampleArea(u, uc, pt);
    if (!(pdfA > 0)) return 0;
    Vec3f d = pt.p - ref;
    float d2 = lengthSquared(d);
    if (!(d2 > 0)) return 0;
    float cos = absDot(pt.ng, d) / std::sqrt(d2);
    if (!(cos > 1e-7f)) return 0;
    return pdfA * d2 / cos;
}

float Shape::pdfToward(const Vec3f &ref, const SurfaceHit &pt) const {
    Vec3f d = pt.p - ref;
    float d2 = lengthSquared(d);
    float cos = absDot(pt.ng, d) / std::sqrt(d2);
    if (!(cos > 1e-7f) || !(d2 > 0)) return 0;
    return pdfArea(pt) * d2 / cos;
}

}  // namespace musa
