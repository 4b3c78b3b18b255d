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

// Both callbacks serve single rays (N = 1, whose layout is the N-wide one's) and the packets
// of the batched renderer and the throughput probe (N = 8 or 16): every valid lane is one ray.
void intersectFn(const RTCIntersectFunctionNArguments *args) {
    auto *s = static_cast<const LocalShape *>(args->geometryUserPtr);
    const unsigned n = args->N;
    RTCRayN *r = RTCRayHitN_RayN(args->rayhit, n);
    RTCHitN *h = RTCRayHitN_HitN(args->rayhit, n);
    for (unsigned k = 0; k < n; ++k) {
        if (!args->valid[k]) continue;
        double t = s->intersect(Vec3f(RTCRayN_org_x(r, n, k), RTCRayN_org_y(r, n, k), RTCRayN_org_z(r, n, k)),
                                Vec3f(RTCRayN_dir_x(r, n, k), RTCRayN_dir_y(r, n, k), RTCRayN_dir_z(r, n, k)),
                                RTCRayN_tnear(r, n, k), RTCRayN_tfar(r, n, k));
        if (t < 0) continue;
        RTCRayN_tfar(r, n, k) = float(t);
        RTCHitN_u(h, n, k) = 0;
        RTCHitN_v(h, n, k) = 0;
        RTCHitN_Ng_x(h, n, k) = RTCHitN_Ng_y(h, n, k) = 0;
        RTCHitN_Ng_z(h, n, k) = 1;
        RTCHitN_primID(h, n, k) = args->primID;
        RTCHitN_geomID(h, n, k) = args->geomID;
        RTCHitN_instID(h, n, k, 0) = args->context->instID[0];
    }
}

void occludedFn(const RTCOccludedFunctionNArguments *args) {
    auto *s = static_cast<const LocalShape *>(args->geometryUserPtr);
    const unsigned n = args->N;
    RTCRayN *r = args->ray;
    for (unsigned k = 0; k < n; ++k) {
        if (!args->valid[k]) continue;
        double t = s->intersect(Vec3f(RTCRayN_org_x(r, n, k), RTCRayN_org_y(r, n, k), RTCRayN_org_z(r, n, k)),
                                Vec3f(RTCRayN_dir_x(r, n, k), RTCRayN_dir_y(r, n, k), RTCRayN_dir_z(r, n, k)),
                                RTCRayN_tnear(r, n, k), RTCRayN_tfar(r, n, k));
        if (t >= 0) RTCRayN_tfar(r, n, k) = -INFINITY;
    }
}

}  // namespace

LocalShape::LocalShape(const Transform &toWorld) : toWorld_(toWorld), toLocal_(toWorld.inverse()) {
    const auto &m = toWorld.matrix().m;
    double a[3][3];
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) a[r][c] = m[r][c];
    // The inverse of the 3x3 part from its cofactors; the translation follows.
    double inv[3][3] = {{a[1][1] * a[2][2] - a[1][2] * a[2][1], a[0][2] * a[2][1] - a[0][1] * a[2][2],
                         a[0][1] * a[1][2] - a[0][2] * a[1][1]},
                        {a[1][2] * a[2][0] - a[1][0] * a[2][2], a[0][0] * a[2][2] - a[0][2] * a[2][0],
                         a[0][2] * a[1][0] - a[0][0] * a[1][2]},
                        {a[1][0] * a[2][1] - a[1][1] * a[2][0], a[0][1] * a[2][0] - a[0][0] * a[2][1],
                         a[0][0] * a[1][1] - a[0][1] * a[1][0]}};
    double det = a[0][0] * inv[0][0] + a[0][1] * inv[1][0] + a[0][2] * inv[2][0];
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) exactInverse_[r][c] = inv[r][c] / det;
        exactInverse_[r][3] = -(exactInverse_[r][0] * m[0][3] + exactInverse_[r][1] * m[1][3] + exactInverse_[r][2] * m[2][3]);
    }
}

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
