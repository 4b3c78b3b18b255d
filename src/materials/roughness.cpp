// The roughness of the microfacet materials (rough_conductor, rough_plastic,
// rough_dielectric), read one way for all three.
#include <algorithm>
#include "materials/factories.h"
#include "scene/load_context.h"
#include "textures/texture.h"

namespace musa {

float Roughness::alpha(const SurfaceHit &h) const {
    float r = clamp(texture->evalScalar(h), 0, 1);
    return std::max(isAlpha ? r : r * r, 1e-3f);
}

Roughness readRoughness(const Props &p, LoadContext &ctx) {
    return {ctx.texture(p, {"alpha", "roughness"}, Color3(0.3f)), p.has({"alpha"})};
}

}  // namespace musa
