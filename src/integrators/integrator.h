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
    /// Called once before rendering.
    virtual void preprocess(const Scene &) {}
    /// One-sample estimate of the radiance arriving at ray.o from direction -ray.d.
    virtual Color3 Li(const Scene &scene, Sampler &sampler, const Ray &ray) const = 0;
    /// True if the integrator samples lights (and so sees point and directional lights).
    virtual bool samplesLights() const { return false; }
};

using IntegratorPtr = std::shared_ptr<Integrator>;

}  // namespace musa
