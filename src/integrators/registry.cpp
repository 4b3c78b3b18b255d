#include <climits>
#include "integrators/factories.h"
#include "integrators/registry.h"

namespace musa {

PathSettings readPathSettings(const Props &p) {
    PathSettings s;
    s.maxBounces = p.getInt({"max_bounces", "max_depth"}, 64);
    if (s.maxBounces < 0 || s.maxBounces > 100000)
        p.fail("expected max_bounces between 0 and 100000, got " + std::to_string(s.maxBounces), {"max_bounces"});
    s.maxMediumBounces = p.getInt({"max_medium_bounces"}, 1 << 20);
    if (s.maxMediumBounces < 0) p.fail("expected max_medium_bounces >= 0", {"max_medium_bounces"});
    s.rrDepth = p.getInt({"rr_depth"}, 5);
    if (s.rrDepth < 1) p.fail("expected rr_depth >= 1", {"rr_depth"});
    if (!p.getBool({"russian_roulette"}, true)) s.rrDepth = INT_MAX;
    p.ignore({"recursive"});
    return s;
}

const Registry<const Integrator> &integratorRegistry() {
    static const Registry<const Integrator> r = [] {
        Registry<const Integrator> reg("integrator");
        reg.add({"normals"}, createNormalsIntegrator);
        reg.add({"ao", "ambient_occlusion"}, createAOIntegrator);
        reg.add({"path_tracer_mats", "path_mats"}, createPathMatsIntegrator);
        reg.add({"path_tracer_nee", "path_nee"}, createPathNeeIntegrator);
        reg.add({"path_tracer_mixture", "path_mixture"}, createPathMixtureIntegrator);
        reg.add({"path_tracer_mis", "path_mis", "path_tracer_env_map", "path_tracer", "path",
                 "volpath", "path_tracer_volume"}, createPathMisIntegrator);
        return reg;
    }();
    return r;
}

}  // namespace musa
