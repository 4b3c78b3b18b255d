// Metals. Rough: a microfacet (GGX or Beckmann) conductor, f = F(wo.m) D(m) G(wo, wi) / (4 cos_o cos_i),
// sampled by visible normals; `roughness` r gives alpha = r^2 (`alpha` sets it directly),
// anisotropic as AnisotropicRoughness reads it (materials/factories.h). Smooth
// ("conductor", darts' exporter and Mitsuba 3): a mirror weighted by the Fresnel reflectance. Fresnel, for both: complex (eta, k) from `material`
// presets or given directly, else Schlick with `albedo` (or `color`, the exporter's) as
// the reflectance at normal incidence.
#include <map>
#include "materials/factories.h"
#include "materials/microfacet.h"
#include "params/load_context.h"
#include "params/names.h"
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
// Mitsuba 3's names (chemical symbols) for the same metals.
const std::map<std::string, std::string> kSymbols = {{"au", "gold"}, {"ag", "silver"}, {"cu", "copper"}, {"al", "aluminium"}};

/// A conductor's Fresnel reflectance, as read from the scene: complex (eta, k), Schlick, or 1.
struct ConductorFresnel {
    TexturePtr albedo;  // complex: a tint; else Schlick's reflectance at normal incidence
    bool complex = false;
    bool perfect = false;  // F = 1 ("none")
    Conductor c{};
    Color3 eval(const SurfaceHit &h, float cosI) const {
        if (perfect) return albedo->eval(h);
        if (complex)
            return Color3(fresnelConductor(cosI, c.eta.x, c.k.x), fresnelConductor(cosI, c.eta.y, c.k.y),
                          fresnelConductor(cosI, c.eta.z, c.k.z)) * albedo->eval(h);
        Color3 f0 = albedo->eval(h);
        float w = std::pow(1 - clamp(cosI, 0, 1), 5.0f);
        return f0 + (Color3(1) - f0) * w;
    }
};

class RoughConductor final : public Material {
public:
    RoughConductor(ConductorFresnel fresnel, AnisotropicRoughness roughness)
        : fresnel_(std::move(fresnel)), rough_(std::move(roughness)) {}

    bool sample(const SurfaceHit &h, const Vec3f &woShading, Vec2f u, float, BSDFSample &s) const override {
        if (woShading.z <= 0) return false;
        Vec3f wo = toLobe(woShading);
        Microfacet d = dist(h);
        Vec3f m = d.sampleVisible(wo, u);
        Vec3f wi = reflect(wo, m);
        if (wi.z <= 0) return false;
        s.pdf = d.pdfVisible(wo, m) / (4 * dot(wo, m));
        if (!(s.pdf > 0)) return false;
        s.weight = fresnel_.eval(h, dot(wo, m)) * (d.G(wo, wi) / d.G1(wo));
        s.wi = fromLobe(wi);
        s.delta = false;
        return true;
    }
    Color3 eval(const SurfaceHit &h, const Vec3f &woShading, const Vec3f &wiShading) const override {
        if (woShading.z <= 0 || wiShading.z <= 0) return Color3(0);
        Vec3f wo = toLobe(woShading), wi = toLobe(wiShading);
        Vec3f m = normalize(wo + wi);
        Microfacet d = dist(h);
        return fresnel_.eval(h, dot(wo, m)) * (d.D(m) * d.G(wo, wi) / (4 * wo.z));
    }
    float pdf(const SurfaceHit &h, const Vec3f &woShading, const Vec3f &wiShading) const override {
        if (woShading.z <= 0 || wiShading.z <= 0) return 0;
        Vec3f wo = toLobe(woShading), wi = toLobe(wiShading);
        Vec3f m = normalize(wo + wi);
        return dist(h).pdfVisible(wo, m) / (4 * dot(wo, m));
    }

private:
    Microfacet dist(const SurfaceHit &h) const { return rough_.at(h); }
    Vec3f toLobe(const Vec3f &v) const { return rough_.toLobe(v); }
    Vec3f fromLobe(const Vec3f &v) const { return rough_.fromLobe(v); }
    ConductorFresnel fresnel_;
    AnisotropicRoughness rough_;
};

class SmoothConductor final : public DeltaMaterial {
public:
    explicit SmoothConductor(ConductorFresnel fresnel) : fresnel_(std::move(fresnel)) {}
    bool sample(const SurfaceHit &h, const Vec3f &wo, Vec2f, float, BSDFSample &s) const override {
        if (wo.z <= 0) return false;
        s.wi = Vec3f(-wo.x, -wo.y, wo.z);
        s.pdf = 1;
        s.delta = true;
        s.weight = fresnel_.eval(h, wo.z);
        return true;
    }

private:
    ConductorFresnel fresnel_;
};

ConductorFresnel readFresnel(const Props &p, LoadContext &ctx) {
    ConductorFresnel f;
    if (p.has({"material"})) {
        std::string name = canonicalLowerName(p.getString({"material"}));
        if (name == "none") {  // Mitsuba 3's default: a perfect mirror, F = 1 (times the tint)
            f.albedo = ctx.texture(p, {"specular_reflectance", "tint", "color"}, Color3(1));
            f.perfect = true;
            return f;
        }
        if (auto symbol = kSymbols.find(name); symbol != kSymbols.end()) name = symbol->second;
        auto it = kPresets.find(name);
        if (it == kPresets.end()) {
            std::vector<std::string> names = {"none"};
            for (auto &[n, v] : kPresets) names.push_back(n);
            for (auto &[n, v] : kSymbols) names.push_back(n);
            p.fail("unknown conductor \"" + p.getString({"material"}) + "\"" + didYouMean(name, names), {"material"});
        }
        f.c = it->second;
        f.complex = true;
        f.albedo = ctx.texture(p, {"specular_reflectance", "tint", "color"}, Color3(1));
    } else if (p.has({"eta"}) || p.has({"k"})) {
        f.c.eta = p.getVec3({"eta"}, Vec3f(0.2f));
        f.c.k = p.getVec3({"k"}, Vec3f(3));
        f.complex = true;
        f.albedo = ctx.texture(p, {"specular_reflectance", "tint", "color"}, Color3(1));
    } else {
        f.albedo = ctx.texture(p, {"albedo", "specular_reflectance", "color"}, Color3(0.9f));
    }
    return f;
}
}  // namespace

MaterialPtr createRoughConductor(const Props &p, LoadContext &ctx) {
    AnisotropicRoughness rough = readAnisotropicRoughness(p, ctx);
    return std::make_shared<RoughConductor>(readFresnel(p, ctx), std::move(rough));
}

MaterialPtr createConductor(const Props &p, LoadContext &ctx) { return std::make_shared<SmoothConductor>(readFresnel(p, ctx)); }

}  // namespace musa
