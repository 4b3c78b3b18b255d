#include "materials/factories.h"
#include "materials/registry.h"

namespace musa {

namespace {
// Every material accepts "normal_map" and "bump_map" keys (with their settings).
Registry<const Material>::Factory detailed(MaterialPtr (*f)(const Props &, LoadContext &)) {
    return [f](const Props &p, LoadContext &ctx) -> MaterialPtr {
        MaterialPtr m = f(p, ctx);
        if (p.has({"bump_map"})) m = makeBumpMapped(m, p, ctx, {"bump_map"});
        if (p.has({"normal_map"})) m = makeNormalMapped(m, p, ctx, {"normal_map"});
        return m;
    };
}
}  // namespace

namespace {
Registry<const Material> &registry() {
    static Registry<const Material> r = [] {
        Registry<const Material> reg("material");
        reg.add({"lambertian", "diffuse"}, detailed(createLambertian));
        reg.add({"metal"}, detailed(createMetal));
        reg.add({"dielectric"}, detailed(createDielectric));
        reg.add({"diffuse_light", "area_light", "emission"}, detailed(createDiffuseLight));
        reg.add({"directional_light", "cone_light"}, detailed(createDirectionalLight));
        reg.add({"phong"}, detailed(createPhong));
        reg.add({"blinn_phong"}, detailed(createBlinnPhong));
        reg.add({"blend", "mix"}, detailed(createBlend));
        reg.add({"add"}, detailed(createAdd));
        reg.add({"transparent", "null"}, createTransparent);
        reg.add({"fresnel_blend"}, detailed(createFresnelBlend));
        reg.add({"normal_map"}, createNormalMapMaterial);
        reg.add({"bump_map"}, createBumpMapMaterial);
        reg.add({"rough_conductor", "roughconductor"}, detailed(createRoughConductor));
        reg.add({"conductor"}, detailed(createConductor));
        reg.add({"thin_dielectric", "thindielectric"}, detailed(createThinDielectric));
        reg.add({"two_sided", "twosided"}, createTwoSided);
        reg.add({"rough_plastic", "roughplastic"}, detailed(createRoughPlastic));
        reg.add({"plastic"}, detailed(createPlastic));
        reg.add({"rough_dielectric", "roughdielectric"}, detailed(createRoughDielectric));
        reg.add({"diffuse_transmission", "diffusetransmission"}, detailed(createDiffuseTransmission));
        reg.add({"translucent"}, detailed(createTranslucent));
        reg.add({"principled"}, detailed(createPrincipled));
        return reg;
    }();
    return r;
}
}  // namespace

const Registry<const Material> &materialRegistry() { return registry(); }

void registerMaterial(std::initializer_list<const char *> names, Registry<const Material>::Factory factory) {
    registry().add(names, std::move(factory));
}

}  // namespace musa
