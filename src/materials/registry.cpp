#include "materials/factories.h"
#include "scene/registries.h"

namespace musa {

const Registry<const Material> &materialRegistry() {
    static const Registry<const Material> r = [] {
        Registry<const Material> reg("material");
        reg.add({"lambertian", "diffuse"}, createLambertian);
        reg.add({"metal"}, createMetal);
        reg.add({"dielectric"}, createDielectric);
        reg.add({"diffuse_light", "area_light"}, createDiffuseLight);
        reg.add({"directional_light", "cone_light"}, createDirectionalLight);
        reg.add({"phong"}, createPhong);
        reg.add({"blinn_phong"}, createBlinnPhong);
        reg.add({"blend"}, createBlend);
        reg.add({"fresnel_blend"}, createFresnelBlend);
        return reg;
    }();
    return r;
}

}  // namespace musa
