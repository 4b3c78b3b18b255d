#include "lights/registry.h"
#include "lights/factories.h"

namespace musa {

const Registry<Light, const Transform &> &lightRegistry() {
    static const Registry<Light, const Transform &> r = [] {
        Registry<Light, const Transform &> reg("light");
        reg.add({"point_light"}, createPointLight);
        reg.add({"spot_light"}, createSpotLight);
        reg.add({"sun_light", "directional_emitter"}, createSunLight);
        return reg;
    }();
    return r;
}

const Registry<Light> &backgroundRegistry() {
    static const Registry<Light> r = [] {
        Registry<Light> reg("background", nullptr, "a colour background is a number or [r, g, b]");
        reg.add({"envmap", "env_map", "environment_map"}, createEnvironmentMap);
        return reg;
    }();
    return r;
}

}  // namespace musa
