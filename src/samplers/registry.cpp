#include "samplers/registry.h"
#include "samplers/sampler.h"

namespace musa {

namespace {

/// "samples" (also "sample_count", "spp"): 1 to 2^24. A sampler's "seed" (darts') is
/// accepted and ignored: the render's seed is --seed (kDefaultSeed when not given).
int readSamples(const Props &s) {
    int spp = s.getInt({"samples", "sample_count", "spp"}, 1);
    if (spp < 1 || spp > (1 << 24)) s.fail("expected samples between 1 and 16777216, got " + std::to_string(spp), {"samples"});
    s.ignore({"dimension", "randomize", "seed"});
    return spp;
}

template <class S>
std::shared_ptr<Sampler> create(const Props &p, LoadContext &) {
    return std::make_shared<S>(readSamples(p), kDefaultSeed);
}

// darts' samplers musa does not have: the Sobol' sampler, also stratified in 2D.
std::shared_ptr<Sampler> createStandIn(const Props &p, LoadContext &ctx) {
    p.warn("sampler \"" + p.type() + "\" is not implemented; using \"sobol\" (also stratified in 2D)", {"type"});
    return create<SobolSampler>(p, ctx);
}

}  // namespace

const Registry<Sampler> &samplerRegistry() {
    static const Registry<Sampler> r = [] {
        Registry<Sampler> reg("sampler", "sobol");
        reg.add({"independent"}, create<IndependentSampler>);
        reg.add({"sobol", "padded_sobol", "ssobol"}, create<SobolSampler>);
        reg.add({"zsobol"}, create<ZSobolSampler>);
        reg.add({"cmj"}, create<CMJSampler>);
        reg.add({"stratified", "oa", "psobol2d", "stochastic_sobol"}, createStandIn);
        return reg;
    }();
    return r;
}

}  // namespace musa
