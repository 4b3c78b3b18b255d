#include "media/factories.h"
#include "params/names.h"

namespace musa {

float readPhaseG(const Props &p) {
    if (!p.has({"phase_function", "phase"})) return 0;
    const json *v = p.find({"phase_function", "phase"});
    if (v->is_string()) {  // a name: isotropic
        std::string t = canonicalName(v->get<std::string>());
        if (t != "isotropic" && t != "isotropic_phase_function")
            p.fail("unknown phase function \"" + v->get<std::string>() + "\" (expected isotropic or an hg object)",
                   {"phase_function", "phase"});
        return 0;
    }
    Props ph = p.child({"phase_function", "phase"});
    std::string t = ph.type("isotropic");
    float g = 0;
    if (t == "hg" || t == "henyey_greenstein") {
        g = ph.getFloat({"g"}, 0);
        if (!(g > -1 && g < 1)) ph.fail("expected g in (-1, 1)", {"g"});
    } else if (t != "isotropic" && t != "isotropic_phase_function") {
        ph.failAt(ph.pathOf("type"), "unknown phase function type \"" + t + "\"" +
                                         didYouMean(t, {"isotropic", "hg"}));
    }
    ph.ignore({"albedo"});
    ph.checkUnused();
    return g;
}

void readCoefficients(const Props &p, Color3 albedoDefault, Color3 &sigmaA, Color3 &sigmaS) {
    if (p.has({"sigma_a"}) || p.has({"sigma_s"})) {
        sigmaA = p.getColor({"sigma_a"}, Color3(0));
        sigmaS = p.getColor({"sigma_s"}, Color3(0));
    } else {
        Color3 sigmaT = p.getColor({"total", "sigma_t", "density"}, Color3(1));
        // darts' isotropic_phase_function carries the albedo inside the phase function.
        Color3 albedo = albedoDefault;
        if (p.has({"phase_function", "phase"}) && p.find({"phase_function", "phase"})->is_object()) {
            const json &ph = *p.find({"phase_function", "phase"});
            for (auto it = ph.begin(); it != ph.end(); ++it)
                if (canonicalName(it.key()) == "albedo") {
                    Props pp(ph, p.sourcePtr(), p.pathOf(p.keyOf({"phase_function", "phase"})));
                    albedo = pp.getColor({"albedo"}, albedo);
                }
        }
        albedo = p.getColor({"albedo"}, albedo);
        sigmaS = sigmaT * albedo;
        sigmaA = sigmaT - sigmaS;
    }
    // darts' exporter writes "real fraction": 1 (all of the density is real, none a null
    // collision); other splits are not read.
    if (p.has({"real_fraction"}) && p.getFloat({"real_fraction"}) != 1)
        p.fail("only a real fraction of 1 is supported (the whole density scatters or absorbs)", {"real_fraction"});
    float scale = p.getPositive({"scale"}, 1);
    sigmaA *= scale;
    sigmaS *= scale;
    for (int c = 0; c < 3; ++c)
        if (!(sigmaA[c] >= 0) || !(sigmaS[c] >= 0))
            p.fail("expected non-negative coefficients (albedo in [0, 1], density >= 0)");
}

MediumPtr createHomogeneousMedium(const Props &p, Color3 albedoDefault) {
    Color3 sigmaA, sigmaS;
    readCoefficients(p, albedoDefault, sigmaA, sigmaS);
    return std::make_shared<Medium>(sigmaA, sigmaS, readPhaseG(p));
}

}  // namespace musa
