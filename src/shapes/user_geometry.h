// Glue for analytic shapes intersected in their local space through Embree user
// geometry. The shape provides intersectLocal(); rays are mapped by the inverse
// transform without renormalising, so the ray parameter t is the same in both spaces.
// The map of ray origins to local space is the exact inverse of the (float) shape-to-world
// matrix, computed and applied in double, so a ray that leaves a shape from beyond the error
// bound of its hit point (SurfaceHit::pError) is on the right side of it in local space
// too, and cannot hit it again.
#pragma once
#include <embree3/rtcore.h>
#include "core/transform.h"
#include "shapes/shape.h"

namespace musa {

/// A point or direction in double precision.
struct Vec3d {
    double x, y, z;
};

class LocalShape : public Shape {
public:
    explicit LocalShape(const Transform &toWorld);
    unsigned attach(RTCDevice device, RTCScene scene) const override;
    /// Nearest hit parameter in (tmin, tmax) of a local-space ray, or a negative value.
    virtual double intersectLocal(const Vec3d &o, const Vec3d &d, double tmin, double tmax) const = 0;
    /// Local-space bounding box.
    virtual Bounds3 localBounds() const = 0;
    Bounds3 bounds() const override;
    /// World-space ray against the shape.
    double intersect(const Vec3f &o, const Vec3f &d, double tmin, double tmax) const {
        // The origin through the exact inverse; the direction needs no such care (its
        // rounding tilts the ray, it does not move it to the other side of the shape).
        const auto &a = exactInverse_;
        Vec3d ol{a[0][0] * o.x + a[0][1] * o.y + a[0][2] * o.z + a[0][3],
                 a[1][0] * o.x + a[1][1] * o.y + a[1][2] * o.z + a[1][3],
                 a[2][0] * o.x + a[2][1] * o.y + a[2][2] * o.z + a[2][3]};
        Vec3f dl = toLocal_.vector(d);
        return intersectLocal(ol, Vec3d{dl.x, dl.y, dl.z}, tmin, tmax);
    }

protected:
    Transform toWorld_, toLocal_;

private:
    double exactInverse_[3][4];  // of toWorld_'s affine part, in double
};

}  // namespace musa
