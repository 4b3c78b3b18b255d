#include <algorithm>
#include <cmath>
#include "shapes/user_geometry.h"

namespace musa {

namespace {
class Quad final : public LocalShape {
public:
    Quad(Vec2f size, const Transform &t) : LocalShape(t), half_(size * 0.5f), size_(size) {}

    double intersectLocal(const Vec3f &o, const Vec3f &d, double tmin, double tmax) const override {
        if (d.z == 0) return -1;
        double t = -double(o.z) / d.z;
        if (!(t > tmin && t < tmax)) return -1;
        double x = o.x + t * d.x, y = o.y + t * d.y;
        if (std::abs(x) > half_.x || std::abs(y) > half_.y) return -1;
        return t;
    }

    void fillHit(const Ray &ray, unsigned, float, float, float t, SurfaceHit &h) const override {
        fillLocal(toLocal_.point(ray(t)), h);
    }

    void fillLocal(Vec3f pl, SurfaceHit &h) const {
        pl.z = 0;
        h.uv = Vec2f(pl.x / size_.x + 0.5f, pl.y / size_.y + 0.5f);
        h.p = toWorld_.point(pl);
        h.ng = normalize(toWorld_.normal(Vec3f(0, 0, 1)));
        h.ns = h.ng;
        h.dpdu = toWorld_.vector(Vec3f(size_.x, 0, 0));
        h.dpdv = toWorld_.vector(Vec3f(0, size_.y, 0));
        h.primId = 0;
        h.shading = Frame(h.ns, h.dpdu);
    }

    float sampleArea(Vec2f u, float, SurfaceHit &pt) const override {
        fillLocal(Vec3f((u.x - 0.5f) * size_.x, (u.y - 0.5f) * size_.y, 0), pt);
        return 1 / area(0);  // an affine map keeps the density uniform
    }
    float pdfArea(const SurfaceHit &) const override { return 1 / area(0); }

    // Uniform sampling of the solid angle the rectangle subtends (Urena, Fajardo and King
    // 2013, "An area-preserving parametrization for spherical rectangles"). Quads that a
    // shear made parallelograms, and rectangles seen nearly edge-on or from so far that
    // the solid angle loses precision, are area sampled instead.
    float sampleToward(const Vec3f &ref, Vec2f u, float uc, SurfaceHit &pt) const override {
        SphericalRect r;
        if (!sphericalRect(ref, r)) return Shape::sampleToward(ref, u, uc, pt);
        double au = u.x * r.S + r.k;
        double fu = (std::cos(au) * r.b0 - r.b1) / std::sin(au);
        double cu = std::clamp((fu > 0 ? 1.0 : -1.0) / std::sqrt(fu * fu + r.b0 * r.b0), -1.0, 1.0);
        double xu = std::clamp(-(cu * r.z0) / std::max(1e-12, std::sqrt(1 - cu * cu)), r.x0, r.x1);
        double d = std::sqrt(xu * xu + r.z0 * r.z0);
        double h0 = r.y0 / std::sqrt(d * d + r.y0 * r.y0), h1 = r.y1 / std::sqrt(d * d + r.y1 * r.y1);
        double hv = h0 + u.y * (h1 - h0), hv2 = hv * hv;
        double yv = hv2 < 1 - 1e-12 ? std::clamp(hv * d / std::sqrt(1 - hv2), r.y0, r.y1) : r.y1;
        // Back to the quad's local coordinates (corner at -half, edges along x and y).
        fillLocal(Vec3f(float(xu - r.x0) * size_.x / float(r.x1 - r.x0) - half_.x,
                        float(yv - r.y0) * size_.y / float(r.y1 - r.y0) - half_.y, 0),
                  pt);
        return float(1 / r.S);
    }

    float pdfToward(const Vec3f &ref, const SurfaceHit &pt) const override {
        SphericalRect r;
        if (!sphericalRect(ref, r)) return Shape::pdfToward(ref, pt);
        return float(1 / r.S);
    }

    Bounds3 localBounds() const override { return {Vec3f(-half_.x, -half_.y, 0), Vec3f(half_.x, half_.y, 0)}; }

    float area(unsigned) const override {
        return length(cross(toWorld_.vector(Vec3f(size_.x, 0, 0)), toWorld_.vector(Vec3f(0, size_.y, 0))));
    }

private:
    /// The rectangle in a frame at ref: x, y along its edges, z toward it (z0 < 0).
    struct SphericalRect {
        double x0, x1, y0, y1, z0;
        double b0, b1, k, S;  // Urena et al.'s constants and the solid angle
    };

    bool sphericalRect(const Vec3f &ref, SphericalRect &r) const {
        Vec3f exw = toWorld_.vector(Vec3f(size_.x, 0, 0)), eyw = toWorld_.vector(Vec3f(0, size_.y, 0));
        double exl = length(exw), eyl = length(eyw);
        if (!(exl > 0 && eyl > 0) || std::abs(dot(exw, eyw)) > 1e-4 * exl * eyl) return false;  // not a rectangle
        Vec3f x = exw / float(exl), y = eyw / float(eyl), z = cross(x, y);
        Vec3f d = toWorld_.point(Vec3f(-half_.x, -half_.y, 0)) - ref;
        r.x0 = dot(d, x);
        r.y0 = dot(d, y);
        r.z0 = dot(d, z);
        if (r.z0 > 0) r.z0 = -r.z0;  // look at it from the side with z toward the rectangle
        r.x1 = r.x0 + exl;
        r.y1 = r.y0 + eyl;
        double extent = std::max(exl, eyl);
        if (std::abs(r.z0) < 1e-3 * extent) return false;  // (nearly) in its plane
        auto n = [](double ax, double ay, double az, double bx, double by, double bz, double out[3]) {
            out[0] = ay * bz - az * by, out[1] = az * bx - ax * bz, out[2] = ax * by - ay * bx;
            double l = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2]);
            for (int i = 0; i < 3; ++i) out[i] /= l;
        };
        double n0[3], n1[3], n2[3], n3[3];
        n(r.x0, r.y0, r.z0, r.x1, r.y0, r.z0, n0);  // v00 x v10
        n(r.x1, r.y0, r.z0, r.x1, r.y1, r.z0, n1);  // v10 x v11
        n(r.x1, r.y1, r.z0, r.x0, r.y1, r.z0, n2);  // v11 x v01
        n(r.x0, r.y1, r.z0, r.x0, r.y0, r.z0, n3);  // v01 x v00
        auto angle = [](const double a[3], const double b[3]) {
            return std::acos(std::clamp(-(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]), -1.0, 1.0));
        };
        double g0 = angle(n0, n1), g1 = angle(n1, n2), g2 = angle(n2, n3), g3 = angle(n3, n0);
        r.b0 = n0[2];
        r.b1 = n2[2];
        r.k = 2 * 3.14159265358979323846 - g2 - g3;  // (in double: kPi is a float)
        r.S = g0 + g1 - r.k;
        // Far away, S is a small difference of angles near 2 pi: keep it only while it
        // is accurate (relative error of ~1e-16 * 2 pi / S).
        return r.S > 1e-9 && std::isfinite(r.S);
    }

    Vec2f half_, size_;
};
}  // namespace

ShapePtr makeQuad(Vec2f size, const Transform &toWorld) { return std::make_shared<Quad>(size, toWorld); }

}  // namespace musa
