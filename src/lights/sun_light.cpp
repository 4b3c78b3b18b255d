// A distant light: `irradiance` arrives on a plane facing it, from a uniform disk of
// half-angle `angle` (degrees) around the direction toward the light. With angle 0 it
// is a delta directional light (NEE only); with angle > 0 directions are sampled
// uniformly in the cone and BSDF-sampled rays that escape into the cone see it too.
#include "core/frame.h"
#include "core/warp.h"
#include "lights/factories.h"
#include "params/load_context.h"

namespace musa {

namespace {
class SunLight final : public Light {
public:
    SunLight(Vec3f toSun, Color3 E, float angleDeg)
        : frame_(toSun), E_(E), cosMax_(std::cos(radians(angleDeg))), delta_(angleDeg == 0) {
        float s = std::sin(radians(angleDeg));
        L_ = delta_ ? E : E / (kPi * s * s);  // E = L pi sin^2(alpha) for a uniform disk
    }

    bool sample(const LightContext &, Vec2f u, float, LightSample &s) const override {
        s.dist = INFINITY;
        if (delta_) {
            s.wi = frame_.n;
            s.pdf = 1;
            s.delta = true;
            s.L = E_;
            return true;
        }
        s.wi = frame_.toWorld(warp::squareToUniformCone(u, cosMax_));
        s.pdf = warp::squareToUniformConePdf(Vec3f(0, 0, 1), cosMax_);
        s.delta = false;
        s.L = L_;
        return true;
    }
    float pdf(const LightContext &, const Vec3f &wi, const SurfaceHit *) const override {
        if (delta_) return 0;
        return warp::squareToUniformConePdf(frame_.toLocal(wi), cosMax_);
    }
    Color3 Le(const Vec3f &dir) const override {
        if (delta_ || dot(normalize(dir), frame_.n) < cosMax_) return Color3(0);
        return L_;
    }
    bool isInfinite() const override { return true; }
    bool isDelta() const override { return delta_; }
    float power() const override { return E_.luminance() * kPi * radius_ * radius_; }
    void preprocess(const Vec3f &, float radius) override { radius_ = radius; }

private:
    Frame frame_;
    Color3 E_, L_;
    float cosMax_;
    bool delta_;
    float radius_ = 1;
};
}  // namespace

LightPtr createSunLight(const Props &p, LoadContext &, const Transform &xf) {
    // `direction`: the direction the light travels (as Mitsuba's directional emitter);
    // without it, the light travels along the transform's local -z.
    Vec3f travel = p.has({"direction"}) ? p.getVec3({"direction"}) : xf.vector(Vec3f(0, 0, -1));
    if (!(length(travel) > 0)) p.fail("expected a non-zero direction", {"direction"});
    float angle = p.getPositive({"angle"}, 0, true);
    if (angle > 90) p.fail("expected a sun half-angle in [0, 90] degrees", {"angle"});
    return std::make_shared<SunLight>(-normalize(travel), p.getColor({"irradiance", "power"}, Color3(1)), angle);
}

}  // namespace musa
