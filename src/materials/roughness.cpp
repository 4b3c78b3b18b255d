// The roughness of the microfacet materials (rough_conductor, rough_plastic,
// rough_dielectric), read one way for all three; and the anisotropy of the first and last.
#include <algorithm>
#include <cmath>
#include "materials/factories.h"
#include "params/load_context.h"
#include "params/names.h"
#include "textures/texture.h"

namespace musa {

float Roughness::alpha(const SurfaceHit &h) const {
    float r = clamp(texture->evalScalar(h), 0, 1);
    return std::max(isAlpha ? r : r * r, 1e-3f);
}

Roughness readRoughness(const Props &p, LoadContext &ctx) {
    Roughness r{ctx.texture(p, {"alpha", "roughness"}, Color3(0.3f)), p.has({"alpha"})};
    std::string dist = canonicalLowerName(p.getString({"distribution"}, "ggx"));
    if (dist == "beckmann") r.kind = MicrofacetKind::Beckmann;
    else if (dist != "ggx" && dist != "trowbridge_reitz")
        p.warn("the \"" + p.getString({"distribution"}) + "\" distribution is read as ggx (musa has ggx and beckmann)",
               {"distribution"});
    r.masking = readMasking(p);
    return r;
}

Masking readMasking(const Props &p) {
    return p.getChoice({"masking"}, {"height_correlated", "separable"}, "height_correlated") == "separable"
               ? Masking::Separable
               : Masking::HeightCorrelated;
}

Microfacet AnisotropicRoughness::at(const SurfaceHit &h) const {
    float a = u.alpha(h);
    if (v) return Microfacet(a, v->alpha(h), u.kind, u.masking).at(h.regularize);
    float k = std::sqrt(1 - 0.9f * std::abs(anisotropy));  // pbrt/Disney-style anisotropy
    if (anisotropy < 0) k = 1 / k;                          // (Blender's sign: along the bitangent)
    return Microfacet(a / k, a * k, u.kind, u.masking).at(h.regularize);
}

AnisotropicRoughness readAnisotropicRoughness(const Props &p, LoadContext &ctx) {
    AnisotropicRoughness r;
    r.u = readRoughness(p, ctx);
    if (p.has({"alpha_u"}) || p.has({"alpha_v"})) {  // Mitsuba 3's two alphas (default 0.1 each)
        for (const char *other : {"alpha", "roughness", "anisotropy"})
            if (p.has({other}))
                p.fail("alpha_u and alpha_v are the lobe's two alphas: give them, or alpha or roughness (with anisotropy), "
                       "not both",
                       {other});
        r.u.texture = ctx.texture(p, {"alpha_u"}, Color3(0.1f));
        r.u.isAlpha = true;
        r.v = Roughness{ctx.texture(p, {"alpha_v"}, Color3(0.1f)), true, r.u.kind, r.u.masking};
    }
    r.anisotropy = p.getFloat({"anisotropy"}, 0);
    if (!(r.anisotropy >= -1 && r.anisotropy <= 1)) p.fail("expected anisotropy in [-1, 1]", {"anisotropy"});
    float rotation = p.getFloat({"rotation"}, 0);  // of the lobe about the normal, in turns (Blender's)
    if (!std::isfinite(rotation)) p.fail("expected a finite rotation (in turns)", {"rotation"});
    rotation -= std::floor(rotation);
    r.rotCos = std::cos(2 * kPi * rotation);
    r.rotSin = std::sin(2 * kPi * rotation);
    return r;
}

}  // namespace musa
