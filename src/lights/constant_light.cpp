// The colour background as a light: the same radiance from every direction.
#include "core/warp.h"
#include "lights/light.h"

namespace musa {

namespace {
class ConstantInfiniteLight final : public Light {
public:
    explicit ConstantInfiniteLight(Color3 L) : L_(L) {}
    bool sample(const LightContext &, Vec2f u, float, LightSample &s) const override {
        s.wi = warp::squareToUniformSphere(u);
        s.pdf = warp::squareToUniformSpherePdf(s.wi);
        s.L = L_;
        s.dist = INFINITY;
        s.delta = false;
        return true;
    }
    float pdf(const LightContext &, const Vec3f &wi, const SurfaceHit *) const override {
        return warp::squareToUniformSpherePdf(wi);
    }
    // Power through a disk of the scene's radius, from all of the sphere.
    float power() const override { return L_.luminance() * kPi * radius_ * radius_ * 4 * kPi; }
    bool isInfinite() const override { return true; }
    bool foundAsWellByScattering() const override { return true; }
    Color3 Le(const Vec3f &) const override { return L_; }
    void preprocess(const Vec3f &, float radius) override { radius_ = radius; }

private:
    Color3 L_;
    float radius_ = 1;
};
}  // namespace

LightPtr makeConstantInfiniteLight(Color3 radiance) { return std::make_shared<ConstantInfiniteLight>(radiance); }

}  // namespace musa
