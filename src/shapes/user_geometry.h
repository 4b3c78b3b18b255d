// Glue for analytic shapes intersected in their local space through Embree user
// geometry. The shape provides intersectLocal(); rays are mapped by the inverse
// transform without renormalising, so the ray parameter t is the same in both spaces.
#pragma once
#include <embree3/rtcore.h>
#include "core/transform.h"
#include "shapes/shape.h"

namespace musa {

class LocalShape : public Shape {
public:
    explicit LocalShape(const Transform &toWorld) : toWorld_(toWorld), toLocal_(toWorld.inverse()) {}
    unsigned attach(RTCDevice device, RTCScene scene) const override;
    /// Nearest hit parameter in (tmin, tmax) of a local-space ray, or a negative value.
    virtual double intersectLocal(const Vec3f &o, const Vec3f &d, double tmin, double tmax) const = 0;
    /// Local-space bounding box.
    virtual Bounds3 localBounds() const = 0;
    Bounds3 bounds() const override;
    /// World-space ray against the shape.
    double intersect(const Vec3f &o, const Vec3f &d, double tmin, double tmax) const {
        return intersectLocal(toLocal_.point(o), toLocal_.vector(d), tmin, tmax);
    }

protected:
    Transform toWorld_, toLocal_;
};

}  // namespace musa
