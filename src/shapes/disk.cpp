// A disk of radius R at the local origin, in the plane z = 0, normal +z (darts' exporter
// writes Blender's disk area lights as these). UV as pbrt-v4's disk: u = phi / (2 pi) with
// phi = atan2(y, x) in [0, 2 pi), v = 1 - r / R (0 on the rim, 1 at the centre).
#include <cmath>
#include "core/trig.h"
#include "core/warp.h"
#include "shapes/user_geometry.h"

namespace musa {

namespace {
class Disk final : public LocalShape {
public:
    Disk(float radius, const Transform &t) : LocalShape(t), r_(radius) {
        ng_ = normalize(toWorld_.normal(Vec3f(0, 0, 1)));
        // An affine map scales every area in the plane by the same factor.
        area_ = kPi * r_ * r_ * length(cross(toWorld_.vector(Vec3f(1, 0, 0)), toWorld_.vector(Vec3f(0, 1, 0))));
    }

    double intersectLocal(const Vec3d &o, const Vec3d &d, double tmin, double tmax) const override {
        if (d.z == 0) return -1;
        double t = -o.z / d.z;
        if (!(t > tmin && t < tmax)) return -1;
        double x = o.x + t * d.x, y = o.y + t * d.y;
        if (x * x + y * y > double(r_) * r_) return -1;
        return t;
    }

    void fillHit(const Ray &ray, unsigned, float, float, float t, SurfaceHit &h) const override {
        fillLocal(toLocal_.point(ray(t)), h);
    }

    void fillLocal(Vec3f pl, SurfaceHit &h) const {
        pl.z = 0;
        float r = std::sqrt(pl.x * pl.x + pl.y * pl.y);
        float phi = atan2Poly(pl.y, pl.x);
        if (phi < 0) phi += 2 * kPi;
        h.uv = Vec2f(std::min(phi * kInv2Pi, 0x1.fffffep-1f), std::max(0.0f, 1 - r / r_));
        h.p = toWorld_.point(pl);
        h.pError = toWorld_.pointError(pl);  // (exact in the plane z = 0)
        h.ng = ng_;
        h.ns = ng_;
        // p = (1 - v) R (cos phi, sin phi, 0): dp/du = 2 pi (-y, x, 0), dp/dv = -R (cos phi, sin phi, 0).
        float c = r > 0 ? pl.x / r : 1, s = r > 0 ? pl.y / r : 0;
        h.dpdu = toWorld_.vector(Vec3f(-pl.y, pl.x, 0) * (2 * kPi));  // 0 at the centre: the frame picks a tangent
        h.dpdv = toWorld_.vector(Vec3f(-r_ * c, -r_ * s, 0));
        h.primId = 0;
        h.shading = Frame(h.ns, h.dpdu);
    }

    float sampleArea(Vec2f u, float, SurfaceHit &pt) const override {
        Vec2f d = warp::squareToUniformDisk(u) * r_;
        fillLocal(Vec3f(d.x, d.y, 0), pt);
        return 1 / area_;  // an affine map keeps the density uniform
    }
    float pdfArea(const SurfaceHit &) const override { return 1 / area_; }

    Bounds3 localBounds() const override { return {Vec3f(-r_, -r_, 0), Vec3f(r_, r_, 0)}; }
    float area(unsigned) const override { return area_; }

private:
    float r_;
    Vec3f ng_;
    float area_ = 0;
};
}  // namespace

ShapeBuildPtr makeDisk(float radius, const Transform &toWorld) { return std::make_shared<Disk>(radius, toWorld); }

}  // namespace musa
