// Rough metal: a GGX microfacet conductor, f = F(wo.m) D(m) G(wo, wi) / (4 cos_o cos_i),
// sampled by visible normals. Fresnel: complex (eta, k) from `material` presets or given
// directly, else Schlick with `albedo` as the reflectance at normal incidence.
// `roughness` r gives alpha = r^2 (`alpha` sets it directly); `anisotropy` stretches it.
#include <map>
#include "materials/factories.h"
#include "materials/microfacet.h"
#include "scene/load_context.h"
#include "scene/names.h"
#include "textures/texture.h"

namespace musa {

namespace {
struct Conductor {
    Vec3f eta, k;
};
// RGB fits of measured spectra (at about 650, 550, 450 nm), as used by pbrt scenes.
const std::map<std::string, Conductor> kPresets = {
    {"gold", {{0.143f, 0.374f, 1.442f}, {3.983f, 2.386f, 1.603f}}},
    {"silver", {{0.155f, 0.117f, 0.138f}, {4.828f, 3.122f, 2.147f}}},
    {"copper", {{0.200f, 0.924f, 1.102f}, {3.912f, 2.452f, 2.142f}}},
    {"aluminium", {{1.657f, 0.880f, 0.521f}, {9.224f, 6.270f, 4.837f}}},
    {"aluminum", {{1.657f, 0.880f, 0.521f}, {9.224f, 6.270f, 4.837f}}},
};

class RoughConductor final : public Material {
public:
    RoughConductor(TexturePtr albedo, TexturePtr roughness, bool alphaDirect, float anisotropy, bool complex, Conductor c)
        : albedo_(albedo), rough_(roughness), alphaDirect_(alphaDirect), aniso_(anisotropy), complex_(complex), c_(c) {}

    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f u, float, BSDFSample &s) const override {
        if (wo.z <= 0) return false;
        GGX d = dist(h);
        Vec3f m = d.sampleVisible(wo, u);
        s.wi = reflect(wo, m);
        if (s.wi.z <= 0) return false;
        s.pdf = d.pdfVisible(wo, m) / (4 * dot(wo, m));
        if (!(s.pdf > 0)) return false;
        s.weight = fresnel(h, dot(wo, m)) * (d.G(wo, s.wi) / d.G1(wo));
        s.delta = false;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return Color3(0);
        Vec3f m = normalize(wo + wi);
        GGX d = dist(h);
        return fresnel(h, dot(wo, m)) * (d.D(m) * d.G(wo, wi) / (4 * wo.z));
    }
    float pdf(const SurfaceHit &h, const Vec3f &wo, const Vec3f &wi) const override {
        if (wo.z <= 0 || wi.z <= 0) return 0;
        Vec3f m = normalize(wo + wi);
        return dist(h).pdfVisible(wo, m) / (4 * dot(wo, m));
    }

private:
    GGX dist(const SurfaceHit &h) const {
        float r = clamp(rough_->evalScalar(h), 0, 1);
        float a = alphaDirect_ ? r : r * r;
        a = std::max(a, 1e-3f);
        float k = std::sqrt(1 - 0.9f * aniso_);  // pbrt/Disney-style anisotropy
        return GGX(a / k, a * k).at(h.regularize);
    }
    Color3 fresnel(const SurfaceHit &h, float cosI) const {
        if (complex_)
            return Color3(fresnelConductor(cosI, c_.eta.x, c_.k.x), fresnelConductor(cosI, c_.eta.y, c_.k.y),
                          fresnelConductor(cosI, c_.eta.z, c_.k.z)) * albedo_->eval(h);
        Color3 f0 = albedo_->eval(h);
        float w = std::pow(1 - clamp(cosI, 0, 1), 5.0f);
        return f0 + (Color3(1) - f0) * w;
    }
    TexturePtr albedo_, rough_;
    bool alphaDirect_;
    float aniso_;
    bool complex_;
    Conductor c_;
};
}  // namespace

MaterialPtr createRoughConductor(const Props &p, LoadContext &ctx) {
    bool alphaDirect = p.has({"alpha"});
    TexturePtr rough = ctx.texture(p, {"alpha", "roughness"}, Color3(0.3f));
    float aniso = p.getFloat({"anisotropy"}, 0);
    if (aniso < 0 || aniso > 1) p.fail("expected anisotropy in [0, 1]", {"anisotropy"});
    std::string dist = p.getString({"distribution"}, "ggx");
    if (dist != "ggx") p.warn("only the ggx distribution is implemented; using ggx", {"distribution"});
    Conductor c{};
    bool complex = false;
    TexturePtr albedo;
    if (p.has({"material"})) {
        std::string name = p.getString({"material"});
        auto it = kPresets.find(name);
        if (it == kPresets.end()) {
            std::vector<std::string> names;
            for (auto &[n, v] : kPresets) names.push_back(n);
            p.fail("unknown conductor \"" + name + "\"" + didYouMean(name, names), {"material"});
        }
        c = it->second;
        complex = true;
        albedo = ctx.texture(p, {"specular_reflectance", "tint"}, Color3(1));
    } else if (p.has({"eta"}) || p.has({"k"})) {
        c.eta = p.getVec3({"eta"}, Vec3f(0.2f));
        c.k = p.getVec3({"k"}, Vec3f(3));
        complex = true;
        albedo = ctx.texture(p, {"specular_reflectance", "tint"}, Color3(1));
    } else {
        albedo = ctx.texture(p, {"albedo", "specular_reflectance"}, Color3(0.9f));
    }
    return std::make_shared<RoughConductor>(albedo, rough, alphaDirect, aniso, complex, c);
}

}  // namespace musa
