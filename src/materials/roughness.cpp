// The roughness of the microfacet materials (rough_conductor, rough_plastic,
// rough_dielectric), read one way for all three.
#include <algorithm>
#include "materials/factories.h"
#include "scene/load_context.h"
#include "scene/names.h"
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
    return r;
}

}  // namespace musa
