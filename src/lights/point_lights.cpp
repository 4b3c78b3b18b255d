// Lights at a point: `point light` (isotropic) and `spot light` (a cone whose edge fades:
// smoothly in the cosine, Blender's, or linearly in the angle, Mitsuba 3's `spot`). Only light sampling (NEE, MIS) can see them: they are not surfaces that camera or
// BSDF rays could hit. With a `radius` (Blender's, which darts' exporter writes) the light
// leaves a ball of that radius around the point, as Blender's point and spot lights do:
// each direction toward the ball is drawn uniformly in the cone the ball subtends, with
// radiance I / (pi r^2), which gives exactly the irradiance I / d^2 of the point at any
// distance d > r, now with soft shadows. Points inside the ball get no light from it.
#include <algorithm>
#include <cmath>
#include "core/frame.h"
#include "core/trig.h"
#include "core/warp.h"
#include "lights/factories.h"
#include "params/load_context.h"

namespace musa {

namespace {
class PointLight final : public Light {
public:
    PointLight(Vec3f p, Color3 intensity, Vec3f axis, float cosOuter, float cosInner, float radius, bool linear = false)
        : p_(p), I_(intensity), axis_(axis), cosOuter_(cosOuter), cosInner_(cosInner), radius_(radius),
          linear_(linear), outer_(std::acos(std::clamp(cosOuter, -1.0f, 1.0f))),
          inner_(std::acos(std::clamp(cosInner, -1.0f, 1.0f))) {}

    bool sample(const LightContext &at, Vec2f u, float, LightSample &s) const override {
        const Vec3f &ref = at.p;
        Vec3f d = p_ - ref;
        float d2 = lengthSquared(d);
        if (!(d2 > 0)) return false;
        float dist = std::sqrt(d2);
        Vec3f toCentre = d / dist;
        s.delta = true;  // (no other technique can find the light: no MIS)
        if (radius_ > 0) {
            if (!(dist > radius_)) return false;
            // The cone of the ball: 1 - cos(theta_max) without the cancellation of small cones.
            float sin2 = radius_ * radius_ / d2, cosMax = std::sqrt(std::max(0.0f, 1 - sin2));
            float oneMinusCos = sin2 / (1 + cosMax);
            float w = u.x * oneMinusCos;  // 1 - cos(theta) of the drawn direction
            float z = 1 - w, r = std::sqrt(std::max(0.0f, w * (2 - w))), sp, cp;
            sinCos2Pi(u.y, sp, cp);
            s.wi = normalize(Frame(toCentre).toWorld(Vec3f(r * cp, r * sp, z)));
            // Where it meets the ball: the nearer root of |ref + t wi - p|^2 = radius^2.
            float b = dist * z, disc = radius_ * radius_ - d2 * r * r;
            s.dist = std::max(0.0f, b - std::sqrt(std::max(0.0f, disc)));
            s.p = ref + s.wi * s.dist;
            s.pdf = 1 / (2 * kPi * oneMinusCos);
            s.L = I_ * (falloff(-toCentre) / (kPi * radius_ * radius_));
            return !s.L.isBlack();
        }
        s.wi = toCentre;
        s.dist = dist;
        s.p = p_;
        s.pdf = 1;
        s.L = I_ * (falloff(-s.wi) / d2);
        return !s.L.isBlack();
    }
    float pdf(const LightContext &, const Vec3f &, const SurfaceHit *) const override { return 0; }
    bool isDelta() const override { return true; }
    bool position(Vec3f &p) const override {
        p = p_;
        return true;
    }
    bool bounds(LightBounds &b) const override {
        b.box = Bounds3();
        b.box.expand(p_ - Vec3f(radius_));
        b.box.expand(p_ + Vec3f(radius_));
        // A spot emits within its outer cone (measured from its centre, the ball's too).
        b.normals = cosOuter_ <= -1 ? DirectionCone::all() : DirectionCone{axis_, cosOuter_};
        b.cosEmission = 1;
        return true;
    }
    float power() const override {
        // 4 pi for a point; a spot keeps the solid angle of its cone (the soft edge halfway).
        float c = 0.5f * (cosOuter_ + cosInner_);
        return I_.luminance() * 2 * kPi * (1 - c);
    }

private:
    float falloff(const Vec3f &w) const {
        if (cosOuter_ <= -1) return 1;
        float c = dot(w, axis_);
        if (c < cosOuter_) return 0;
        if (c >= cosInner_) return 1;
        if (linear_) return std::clamp((outer_ - std::acos(std::min(c, 1.0f))) / (outer_ - inner_), 0.0f, 1.0f);
        float x = (c - cosOuter_) / (cosInner_ - cosOuter_);
        return x * x * (3 - 2 * x);
    }
    Vec3f p_;
    Color3 I_;
    Vec3f axis_;
    float cosOuter_, cosInner_;
    float radius_;  // 0: a point
    bool linear_;   // the edge fades linearly in the angle, from inner_ to outer_ (radians)
    float outer_, inner_;
};

Vec3f lightPosition(const Props &p, const Transform &xf) {
    return xf.point(p.getVec3({"position", "from"}, Vec3f(0)));
}

/// Intensity (W/sr) from `intensity`, or from `power` spread over `solidAngle`.
Color3 lightIntensity(const Props &p, float solidAngle) {
    if (p.has({"intensity"})) return p.getColor({"intensity"}, Color3(1));
    Color3 P = p.getColor({"power"}, Color3(kPi * 4));
    return P / solidAngle;
}
}  // namespace

LightPtr createPointLight(const Props &p, LoadContext &, const Transform &xf) {
    Color3 I = lightIntensity(p, 4 * kPi);
    return std::make_shared<PointLight>(lightPosition(p, xf), I, Vec3f(0, 0, -1), -2, -2, p.getPositive({"radius"}, 0, true));
}

LightPtr createSpotLight(const Props &p, LoadContext &, const Transform &xf) {
    float radius = p.getPositive({"radius"}, 0, true);
    float cutoff = p.getPositive({"cutoff_angle", "angle"}, 30);
    if (cutoff > 180) p.fail("expected a cutoff angle in (0, 180] degrees", {"cutoff_angle"});
    float blur = p.getPositive({"cutoff_blur", "blur"}, 0, true);
    if (blur > 1) p.fail("expected a cutoff blur in [0, 1]", {"cutoff_blur"});
    Vec3f axis = p.has({"direction"}) ? p.getVec3({"direction"}) : xf.vector(Vec3f(0, 0, -1));
    if (!(length(axis) > 0)) p.fail("expected a non-zero direction", {"direction"});
    std::string falloff = p.getString({"falloff"}, "smooth");
    if (falloff != "smooth" && falloff != "linear") p.fail("expected falloff \"smooth\" or \"linear\"", {"falloff"});
    float cosOuter = std::cos(radians(cutoff)), cosInner = std::cos(radians(cutoff * (1 - blur)));
    float c = 0.5f * (cosOuter + cosInner);
    Color3 I = lightIntensity(p, 2 * kPi * (1 - c));
    return std::make_shared<PointLight>(lightPosition(p, xf), I, normalize(axis), cosOuter, cosInner, radius,
                                        falloff == "linear");
}

}  // namespace musa
