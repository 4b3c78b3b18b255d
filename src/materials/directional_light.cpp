// An emitter that only emits within a cone: radiance `emit` leaves the front side in
// directions within `angle` degrees of `direction` (world space; default the surface
// normal, so angle 90 is a diffuse_light). `falloff` (degrees) softens the edge: the
// emission fades smoothly to 0 over the last `falloff` degrees of the cone.
#include "materials/factories.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class DirectionalLight final : public Material {
public:
    DirectionalLight(TexturePtr emit, bool useNormal, Vec3f dir, float angleDeg, float falloffDeg)
        : emit_(emit), useNormal_(useNormal), dir_(dir), angle_(radians(angleDeg)),
          cosOuter_(std::cos(radians(angleDeg))),
          cosInner_(std::cos(radians(std::max(0.0f, angleDeg - falloffDeg)))) {}

    bool sample(const SurfaceHit &, const Vec3f &, Vec2f, float, BSDFSample &) const override { return false; }
    Color3 eval(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return Color3(0); }
    float pdf(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return 0; }

    Color3 emitted(const SurfaceHit &h, const Vec3f &wo) const override {
        if (wo.z <= 0) return Color3(0);
        // The emitted direction is wo; compare it with the cone axis in the local frame.
        float c = useNormal_ ? wo.z : dot(h.shading.toWorld(wo), dir_);
        if (c < cosOuter_) return Color3(0);
        float t = 1;
        if (c < cosInner_) {  // smoothstep across the soft edge
            float x = (c - cosOuter_) / (cosInner_ - cosOuter_);
            t = x * x * (3 - 2 * x);
        }
        return emit_->eval(h) * t;
    }
    bool isEmissive() const override { return true; }
    /// Average over the front hemisphere: the cone keeps sin^2(angle) of a diffuse
    /// emitter's projected solid angle (exact when the axis is the normal).
    Color3 emittedAverage() const override {
        float s = std::sin(std::min(angle_, kPi / 2));
        return emit_->average() * (s * s);
    }
    bool twoSided() const override { return false; }

private:
    TexturePtr emit_;
    bool useNormal_;
    Vec3f dir_;
    float angle_, cosOuter_, cosInner_;
};
}  // namespace

MaterialPtr createDirectionalLight(const Props &p, LoadContext &ctx) {
    TexturePtr emit = ctx.texture(p, {"emit", "radiance"}, Color3(1));
    bool useNormal = !p.has({"direction"});
    Vec3f dir(0, 0, 1);
    if (!useNormal) {
        dir = p.getVec3({"direction"});
        if (!(length(dir) > 0)) p.fail("expected a non-zero direction", {"direction"});
        dir = normalize(dir);
    }
    float angle = p.getPositive({"angle", "allowed_difference"}, 90);
    if (angle > 180) p.fail("expected an angle in (0, 180] degrees", {"angle"});
    float falloff = p.getPositive({"falloff"}, 0, true);
    if (falloff > angle) p.fail("expected a falloff of at most the angle", {"falloff"});
    return std::make_shared<DirectionalLight>(emit, useNormal, dir, angle, falloff);
}

}  // namespace musa
