// Integrators estimate the radiance arriving along a camera ray.
#pragma once
#include <memory>
#include "core/vector.h"
#include "samplers/sampler.h"

namespace musa {

class Scene;

class Integrator {
public:
    virtual ~Integrator() = default;
    /// A copy of this integrator made ready to render `scene` (per-scene tables, such as
    /// the path tracers' light samplers). The integrator as loaded never changes, so it
    /// may render several scenes, or one scene several times at once.
    virtual std::unique_ptr<const Integrator> prepare(const Scene &scene) const = 0;
    /// One-sample estimate of the radiance arriving at ray.o from direction -ray.d.
    virtual Color3 Li(const Scene &scene, Sampler &sampler, const Ray &ray) const = 0;
    /// True if the integrator samples lights (and so sees point and directional lights).
    virtual bool samplesLights() const { return false; }
};

using IntegratorPtr = std::shared_ptr<const Integrator>;

}  // namespace musa
