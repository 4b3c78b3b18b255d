// darts' Phong and Blinn-Phong lobes. Both are "value = albedo * pdf": the sampling
// weight is the albedo, and directions below the surface are absorbed.
//   phong:       pdf = (n+1)/(2 pi) cos^n(alpha), alpha between wi and the mirror of wo
//   blinn_phong: half vectors h with density (n+1)/(2 pi) cos^n(theta_h), converted to
//                wi by the Jacobian 1 / (4 |wo.h|)
#include "core/frame.h"
#include "core/warp.h"
#include "materials/factories.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {
class Phong final : public Material {
public:
    Phong(TexturePtr albedo, float exponent, bool blinn) : albedo_(albedo), n_(exponent), blinn_(blinn) {}

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float, BSDFSample &s) const override {
        if (wo.z <= 0) return false;
        Vec3f l = warp::squareToCosinePowerHemisphere(u, n_);
        if (blinn_) {
            Vec3f hv = l;  // half vector around the normal
            s.wi = reflect(wo, hv);
        } else {
            Frame f(Vec3f(-wo.x, -wo.y, wo.z));
            s.wi = f.toWorld(l);
        }
        if (s.wi.z <= 0) return false;
        s.pdf = pdf(h, wo, s.wi);
        if (!(s.pdf > 0)) return false;
        s.weight = albedo_->eval(h);
        s.delta = false;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        float p = pdf(h, wo, wi);
        return p > 0 ? albedo_->eval(h) * p : Color3(0);
    }
    float pdf(const SurfaceHit &, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return 0;
        if (blinn_) {
            Vec3f hv = wo + wi;
            float len = length(hv);
            if (!(len > 0)) return 0;
            hv = hv / len;
            float d = dot(wo, hv);
            if (d <= 0) return 0;
            return warp::squareToCosinePowerHemispherePdf(hv, n_) / (4 * d);
        }
        Vec3f r(-wo.x, -wo.y, wo.z);
        float c = dot(r, wi);
        if (c <= 0) return 0;
        return (n_ + 1) * kInv2Pi * std::pow(c, n_);
    }

private:
    TexturePtr albedo_;
    float n_;
    bool blinn_;
};
}  // namespace

namespace {
MaterialPtr createPhongLobe(const Props &p, LoadContext &ctx, bool blinn) {
    // darts' exporter also writes Blender's microfacet "distribution" for these; it has
    // no meaning for a Phong lobe and is read only so that exported scenes load.
    (void)p.getString({"distribution"}, "");
    return std::make_shared<Phong>(ctx.texture(p, {"albedo", "color"}, Color3(0.8f)),
                                   p.getPositive({"exponent"}, 20, true), blinn);
}
}  // namespace

MaterialPtr createPhong(const Props &p, LoadContext &ctx) { return createPhongLobe(p, ctx, false); }

MaterialPtr createBlinnPhong(const Props &p, LoadContext &ctx) { return createPhongLobe(p, ctx, true); }

}  // namespace musa
