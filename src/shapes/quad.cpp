#include <algorithm>
#include <cmath>
#include "core/spherical_rectangle.h"
#include "core/warp.h"
#include "shapes/user_geometry.h"

namespace musa {

namespace {
class Quad final : public LocalShape {
public:
    Quad(Vec2f size, const Transform &t) : LocalShape(t), half_(size * 0.5f), size_(size) {
        // Everything but the hit point is the same all over the quad.
        dpdu_ = toWorld_.vector(Vec3f(size_.x, 0, 0));
        dpdv_ = toWorld_.vector(Vec3f(0, size_.y, 0));
        ng_ = normalize(toWorld_.normal(Vec3f(0, 0, 1)));
        frame_ = Frame(ng_, dpdu_);
        area_ = length(cross(dpdu_, dpdv_));
        isRectangle_ = SphericalRectangle::rectangle(toWorld_.point(Vec3f(-half_.x, -half_.y, 0)), dpdu_, dpdv_, rect_);
    }

    DirectionCone normalCone() const override { return DirectionCone::of(ng_); }

    double intersectLocal(const Vec3d &o, const Vec3d &d, double tmin, double tmax) const override {
        if (d.z == 0) return -1;
        double t = -o.z / d.z;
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
        h.pError = toWorld_.pointError(pl);  // (exact in the plane z = 0)
        h.ng = ng_;
        h.ns = ng_;
        h.dpdu = dpdu_;
        h.dpdv = dpdv_;
        h.primId = 0;
        h.shading = frame_;
    }

    float sampleArea(Vec2f u, float, SurfaceHit &pt) const override {
        fillLocal(Vec3f((u.x - 0.5f) * size_.x, (u.y - 0.5f) * size_.y, 0), pt);
        return 1 / area(0);  // an affine map keeps the density uniform
    }
    float pdfArea(const SurfaceHit &) const override { return 1 / area(0); }

    // Uniform sampling of the solid angle the rectangle subtends (core/spherical_rectangle).
    // Quads that a shear made parallelograms, and rectangles seen nearly edge-on or from so
    // far that the solid angle loses precision, are area sampled instead.
    // From a point on a surface, the uniforms are first warped to follow its cosine.
    float sampleToward(const LightContext &at, Vec2f u, float uc, SurfaceHit &pt) const override {
        SphericalRectangle r;
        if (!sphericalRect(at.p, r)) return Shape::sampleToward(at, u, uc, pt);
        float w[4], warpPdf = 1;
        if (cosineWeights(at, w)) {
            u = warp::squareToBilinear(u, w);
            warpPdf = warp::squareToBilinearPdf(u, w);
        }
        Vec2f st = r.sample(u);
        fillLocal(Vec3f((st.x - 0.5f) * size_.x, (st.y - 0.5f) * size_.y, 0), pt);
        return float(warpPdf / r.solidAngle());
    }

    float pdfToward(const LightContext &at, const SurfaceHit &pt) const override {
        SphericalRectangle r;
        if (!sphericalRect(at.p, r)) return Shape::pdfToward(at, pt);
        float w[4], warpPdf = 1;
        if (cosineWeights(at, w)) warpPdf = warp::squareToBilinearPdf(r.invert(pt.uv), w);  // (uv: the (s, t))
        return float(warpPdf / r.solidAngle());
    }

    Bounds3 localBounds() const override { return {Vec3f(-half_.x, -half_.y, 0), Vec3f(half_.x, half_.y, 0)}; }

    float area(unsigned) const override { return area_; }

private:
    bool sphericalRect(const Vec3f &ref, SphericalRectangle &r) const { return isRectangle_ && r.init(ref, rect_); }
    /// receiverCosine at the rectangle's corners (s, t) = (0, 0), (1, 0), (0, 1), (1, 1),
    /// which SphericalRectangle::sample's square maps to; false in a medium.
    bool cosineWeights(const LightContext &at, float w[4]) const {
        if (!onSurface(at)) return false;
        w[0] = receiverCosine(at, rect_.corner);
        w[1] = receiverCosine(at, rect_.corner + dpdu_);
        w[2] = receiverCosine(at, rect_.corner + dpdv_);
        w[3] = receiverCosine(at, rect_.corner + dpdu_ + dpdv_);
        return true;
    }

    Vec2f half_, size_;
    Vec3f ng_, dpdu_, dpdv_;  // world space
    Frame frame_;
    float area_ = 0;
    SphericalRectangle::Rectangle rect_;
    bool isRectangle_ = false;  // not after a shear
};
}  // namespace

ShapeBuildPtr makeQuad(Vec2f size, const Transform &toWorld) { return std::make_shared<Quad>(size, toWorld); }

}  // namespace musa
