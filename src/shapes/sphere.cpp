#include <cmath>
#include "shapes/user_geometry.h"

namespace musa {

namespace {
class Sphere final : public LocalShape {
public:
    Sphere(float r, const Transform &t) : LocalShape(t), r_(r) {}

    double intersectLocal(const Vec3f &o, const Vec3f &d, double tmin, double tmax) const override {
        // |o + t d|^2 = r^2, solved in double with the numerically stable form.
        double ox = o.x, oy = o.y, oz = o.z, dx = d.x, dy = d.y, dz = d.z;
        double a = dx * dx + dy * dy + dz * dz;
        double b = ox * dx + oy * dy + oz * dz;  // half of the linear coefficient
        // c computed as the squared distance of the closest point, for accuracy far away.
        double tc = -b / a;
        double px = ox + tc * dx, py = oy + tc * dy, pz = oz + tc * dz;
        double r2 = double(r_) * r_;
        double disc = r2 - (px * px + py * py + pz * pz);
        if (disc < 0) return -1;
        double c = ox * ox + oy * oy + oz * oz - r2;
        double q = -(b + std::copysign(std::sqrt(a * disc), b));
        double t0 = q / a, t1 = q != 0 ? c / q : t0;
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > tmin && t0 < tmax) return t0;
        if (t1 > tmin && t1 < tmax) return t1;
        return -1;
    }

    void fillHit(const Ray &ray, unsigned, float, float, float t, SurfaceHit &h) const override {
        Vec3f pl = toLocal_.point(ray(t));
        float len = length(pl);
        pl = len > 0 ? pl * (r_ / len) : Vec3f(0, 0, r_);
        Vec3f nl = pl / r_;
        float phi = std::atan2(-nl.z, nl.x) + kPi;
        float theta = std::acos(clamp(-nl.y, -1, 1));
        h.uv = Vec2f(phi * kInv2Pi, theta * kInvPi);
        float st = std::sin(theta), ct = std::cos(theta), sp = std::sin(phi), cp = std::cos(phi);
        // p(u, v) = r (-sin(th) cos(ph), -cos(th), sin(th) sin(ph)), ph = 2 pi u, th = pi v
        Vec3f dpdu = Vec3f(r_ * st * sp, 0, r_ * st * cp) * (2 * kPi);
        Vec3f dpdv = Vec3f(-r_ * ct * cp, r_ * st, r_ * ct * sp) * kPi;
        h.p = toWorld_.point(pl);
        h.ng = normalize(toWorld_.normal(nl));
        h.ns = h.ng;
        h.dpdu = toWorld_.vector(dpdu);
        h.dpdv = toWorld_.vector(dpdv);
    }

    Bounds3 localBounds() const override { return {Vec3f(-r_), Vec3f(r_)}; }

    float area(unsigned) const override {
        // Exact for similarity transforms; for ellipsoids, Thomsen's approximation.
        Vec3f a(length(toWorld_.vector(Vec3f(r_, 0, 0))), length(toWorld_.vector(Vec3f(0, r_, 0))),
                length(toWorld_.vector(Vec3f(0, 0, r_))));
        const float p = 1.6075f;
        float s = (std::pow(a.x * a.y, p) + std::pow(a.x * a.z, p) + std::pow(a.y * a.z, p)) / 3;
        return 4 * kPi * std::pow(s, 1 / p);
    }

private:
    float r_;
};
}  // namespace

ShapePtr makeSphere(float radius, const Transform &toWorld) { return std::make_shared<Sphere>(radius, toWorld); }

}  // namespace musa
