#include "shapes/user_geometry.h"
#include <cmath>

namespace musa {

namespace {

void boundsFn(const RTCBoundsFunctionArguments *args) {
    auto *s = static_cast<const LocalShape *>(args->geometryUserPtr);
    Bounds3 b = s->bounds();
    // Pad slightly: float rounding of the transformed box must not clip the shape.
    Vec3f pad = (b.hi - b.lo) * 1e-5f + Vec3f(1e-6f) * (1 + maxComponent(max(abs(b.lo), abs(b.hi))));
    args->bounds_o->lower_x = b.lo.x - pad.x;
    args->bounds_o->lower_y = b.lo.y - pad.y;
    args->bounds_o->lower_z = b.lo.z - pad.z;
    args->bounds_o->upper_x = b.hi.x + pad.x;
    args->bounds_o->upper_y = b.hi.y + pad.y;
    args->bounds_o->upper_z = b.hi.z + pad.z;
}

// Both callbacks are reached from rtcIntersect1 / rtcOccluded1 only (N == 1).
void intersectFn(const RTCIntersectFunctionNArguments *args) {
    if (!args->valid[0]) return;
    auto *s = static_cast<const LocalShape *>(args->geometryUserPtr);
    auto *rh = reinterpret_cast<RTCRayHit *>(args->rayhit);
    RTCRay &r = rh->ray;
    double t = s->intersect(Vec3f(r.org_x, r.org_y, r.org_z), Vec3f(r.dir_x, r.dir_y, r.dir_z), r.tnear, r.tfar);
    if (t < 0) return;
    r.tfar = float(t);
    rh->hit.u = 0;
    rh->hit.v = 0;
    rh->hit.Ng_x = rh->hit.Ng_y = 0;
    rh->hit.Ng_z = 1;
    rh->hit.primID = args->primID;
    rh->hit.geomID = args->geomID;
    rh->hit.instID[0] = args->context->instID[0];
}

void occludedFn(const RTCOccludedFunctionNArguments *args) {
    if (!args->valid[0]) return;
    auto *s = static_cast<const LocalShape *>(args->geometryUserPtr);
    auto *r = reinterpret_cast<RTCRay *>(args->ray);
    double t = s->intersect(Vec3f(r->org_x, r->org_y, r->org_z), Vec3f(r->dir_x, r->dir_y, r->dir_z), r->tnear,
                                 r->tfar);
    if (t >= 0) r->tfar = -INFINITY;
}

}  // namespace

unsigned LocalShape::attach(RTCDevice device, RTCScene scene) const {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, 1);
    rtcSetGeometryUserData(g, const_cast<LocalShape *>(this));
    rtcSetGeometryBoundsFunction(g, boundsFn, nullptr);
    rtcSetGeometryIntersectFunction(g, intersectFn);
    rtcSetGeometryOccludedFunction(g, occludedFn);
    rtcCommitGeometry(g);
    unsigned id = rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    return id;
}

Bounds3 LocalShape::bounds() const {
    Bounds3 lb = localBounds(), wb;
    for (int i = 0; i < 8; ++i)
        wb.expand(toWorld_.point(Vec3f(i & 1 ? lb.hi.x : lb.lo.x, i & 2 ? lb.hi.y : lb.lo.y, i & 4 ? lb.hi.z : lb.lo.z)));
    return wb;
}

}  // namespace musa
