// Indices of refraction as a scene gives them: musa's and darts' `ior`, or Mitsuba 3's
// `int_ior` and `ext_ior` (their ratio), each a number or the name of a material.
#include <map>
#include "materials/factories.h"
#include "params/names.h"

namespace musa {

namespace {
// Refractive indices at about 589 nm (the values Mitsuba 3 uses for these names).
const std::map<std::string, float> kNamedIors = {
    {"vacuum", 1.0f},
    {"helium", 1.000036f},
    {"hydrogen", 1.000132f},
    {"air", 1.000277f},
    {"carbon_dioxide", 1.00045f},
    {"water", 1.333f},
    {"acetone", 1.36f},
    {"ethanol", 1.361f},
    {"carbon_tetrachloride", 1.461f},
    {"glycerol", 1.4729f},
    {"benzene", 1.501f},
    {"silicone_oil", 1.52045f},
    {"bromine", 1.661f},
    {"water_ice", 1.31f},
    {"fused_quartz", 1.458f},
    {"pyrex", 1.47f},
    {"acrylic_glass", 1.49f},
    {"polypropylene", 1.49f},
    {"bk7", 1.5046f},
    {"sodium_chloride", 1.544f},
    {"amber", 1.55f},
    {"pet", 1.575f},
    {"diamond", 2.419f},
};

float readOne(const Props &p, Keys keys, float def) {
    const json *v = p.find(keys);
    if (!v) return def;
    if (v->is_string()) {
        std::string name = canonicalLowerName(v->get<std::string>());
        auto it = kNamedIors.find(name);
        if (it != kNamedIors.end()) return it->second;
        std::vector<std::string> names;
        for (const auto &[n, value] : kNamedIors) names.push_back(n);
        p.fail("unknown material \"" + v->get<std::string>() + "\" for an index of refraction" +
                   didYouMeanOrList(name, names),
               keys);
    }
    return p.getPositive(keys, def);
}
}  // namespace

float readIor(const Props &p, float def) {
    bool mitsuba = p.has({"int_ior"}) || p.has({"ext_ior"});
    if (p.has({"ior"})) {
        if (mitsuba) p.fail("give either `ior` or Mitsuba's `int_ior` and `ext_ior`, not both", {"ior"});
        return readOne(p, {"ior"}, def);
    }
    if (!mitsuba) return def;
    float inside = readOne(p, {"int_ior"}, def), outside = readOne(p, {"ext_ior"}, 1.000277f);
    return inside / outside;
}

}  // namespace musa
