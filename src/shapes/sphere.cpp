#include <cmath>
#include "core/trig.h"
#include "core/warp.h"
#include "shapes/user_geometry.h"

namespace musa {

namespace {
class Sphere final : public LocalShape {
public:
    Sphere(float r, const Transform &t, bool embree) : LocalShape(t), r_(r) {
        Vec3f ax = t.vector(Vec3f(1, 0, 0)), ay = t.vector(Vec3f(0, 1, 0)), az = t.vector(Vec3f(0, 0, 1));
        float lx = length(ax), ly = length(ay), lz = length(az);
        detAbs_ = std::abs(dot(ax, cross(ay, az)));
        similarity_ = std::abs(lx - ly) < 1e-4f * lx && std::abs(lx - lz) < 1e-4f * lx &&
                      std::abs(dot(ax, ay)) < 1e-4f * lx * ly && std::abs(dot(ax, az)) < 1e-4f * lx * lz &&
                      std::abs(dot(ay, az)) < 1e-4f * ly * lz;
        worldR_ = r * lx;
        embree_ = embree && similarity_;
    }

    unsigned attach(RTCDevice device, RTCScene scene) const override {
        if (!embree_) return LocalShape::attach(device, scene);
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
        auto *v = static_cast<float *>(
            rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
        Vec3f c = toWorld_.point(Vec3f(0));
        v[0] = c.x;
        v[1] = c.y;
        v[2] = c.z;
        v[3] = worldR_;
        rtcCommitGeometry(g);
        unsigned id = rtcAttachGeometry(scene, g);
        rtcReleaseGeometry(g);
        return id;
    }

    double intersectLocal(const Vec3d &o, const Vec3d &d, double tmin, double tmax) const override {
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
        fillLocal(toLocal_.point(ray(t)), h);
    }

    /// Fills the hit for a local point (projected onto the sphere).
    void fillLocal(Vec3f pl, SurfaceHit &h) const {
        float len = length(pl);
        pl = len > 0 ? pl * (r_ / len) : Vec3f(0, 0, r_);
        Vec3f nl = pl / r_;
        float phi = atan2Poly(-nl.z, nl.x) + kPi;
        float theta = acosPoly(-nl.y);
        h.uv = Vec2f(phi * kInv2Pi, theta * kInvPi);
        // sin and cos of theta and phi are the normal's components (no trigonometry):
        // n = (-sin(th) cos(ph), -cos(th), sin(th) sin(ph)).
        float st = safeSqrt(nl.x * nl.x + nl.z * nl.z), ct = -nl.y, sp = 0, cp = 1;
        if (st > 0) {
            sp = nl.z / st;
            cp = -nl.x / st;
        } else {  // a pole: atan2(-0, x) + pi gives phi = pi (or 0 for x = -0)
            sp = std::sin(phi);
            cp = std::cos(phi);
        }
        // p(u, v) = r (-sin(th) cos(ph), -cos(th), sin(th) sin(ph)), ph = 2 pi u, th = pi v
        Vec3f dpdu = Vec3f(r_ * st * sp, 0, r_ * st * cp) * (2 * kPi);
        Vec3f dpdv = Vec3f(-r_ * ct * cp, r_ * st, r_ * ct * sp) * kPi;
        h.p = toWorld_.point(pl);
        h.pError = toWorld_.pointError(pl, abs(pl) * gamma(5));  // (pbrt-v4's bound for the reprojection)
        h.ng = normalize(toWorld_.normal(nl));
        h.ns = h.ng;
        h.dpdu = toWorld_.vector(dpdu);
        h.dpdv = toWorld_.vector(dpdv);
        h.primId = 0;
        h.shading = Frame(h.ns, h.dpdu);
    }

    float sampleArea(Vec2f u, float, SurfaceHit &pt) const override {
        Vec3f nl = warp::squareToUniformSphere(u);
        fillLocal(nl * r_, pt);
        return pdfAreaLocal(nl);
    }

    float pdfArea(const SurfaceHit &pt) const override {
        return pdfAreaLocal(normalize(toLocal_.point(pt.p)));
    }

    float sampleToward(const LightContext &at, Vec2f u, float uc, SurfaceHit &pt) const override {
        const Vec3f &ref = at.p;
        Vec3f c = toWorld_.point(Vec3f(0));
        float dc2 = lengthSquared(ref - c);
        if (!similarity_ || dc2 <= worldR_ * worldR_ * 1.0001f) return Shape::sampleToward(at, u, uc, pt);
        // Sample the cone of directions the sphere subtends (pbrt-v4's formulation:
        // choose the angle from the cone axis, then the point on the sphere).
        float sin2Max = worldR_ * worldR_ / dc2, sinMax = std::sqrt(sin2Max), cosMax = safeSqrt(1 - sin2Max);
        float oneMinusCosMax = 1 - cosMax;
        float cosT = (cosMax - 1) * u.x + 1, sin2T = 1 - cosT * cosT;
        if (sin2Max < 0.00068523f) {  // < 1.5 degrees: avoid cancellation in 1 - cos
            sin2T = sin2Max * u.x;
            cosT = std::sqrt(1 - sin2T);
            oneMinusCosMax = sin2Max / 2;
        }
        float cosA = sin2T / sinMax + cosT * safeSqrt(1 - sin2T / std::min(1.0f, sin2Max));
        float sinA = safeSqrt(1 - cosA * cosA);
        float sp, cp;
        sinCos2Pi(u.y, sp, cp);
        Frame f(normalize(ref - c));
        Vec3f w = f.toWorld(Vec3f(sinA * cp, sinA * sp, cosA));
        fillLocal(toLocal_.point(c + w * worldR_), pt);
        return 1 / (2 * kPi * oneMinusCosMax);
    }

    float pdfToward(const LightContext &at, const SurfaceHit &pt) const override {
        const Vec3f &ref = at.p;
        Vec3f c = toWorld_.point(Vec3f(0));
        float dc2 = lengthSquared(ref - c);
        if (!similarity_ || dc2 <= worldR_ * worldR_ * 1.0001f) return Shape::pdfToward(at, pt);
        // Only the cap visible from ref is sampled: there dot(p - c, ref - c) > R^2.
        if (dot(pt.p - c, ref - c) < worldR_ * worldR_ * (1 - 1e-4f)) return 0;
        float sin2Max = worldR_ * worldR_ / dc2, cosMax = safeSqrt(1 - sin2Max);
        float oneMinusCosMax = sin2Max < 0.00068523f ? sin2Max / 2 : 1 - cosMax;
        return 1 / (2 * kPi * oneMinusCosMax);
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
    /// Area density of the uniform local sample with normal nl: the local density
    /// 1/(4 pi r^2) divided by how much the transform stretches area there,
    /// |det M| |M^-T n|.
    float pdfAreaLocal(const Vec3f &nl) const {
        float stretch = detAbs_ * length(toWorld_.normal(nl));
        return 1 / (4 * kPi * r_ * r_ * stretch);
    }
    float r_;
    bool similarity_ = false, embree_ = false;
    float worldR_ = 0, detAbs_ = 1;
};
}  // namespace

ShapeBuildPtr makeSphere(float radius, const Transform &toWorld, bool embree) {
    return std::make_shared<Sphere>(radius, toWorld, embree);
}

}  // namespace musa
