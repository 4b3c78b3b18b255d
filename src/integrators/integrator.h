// Integrators estimate the radiance arriving along a camera ray.
#pragma once
#include <memory>
#include <string>
#include "core/vector.h"
#include "integrators/batch.h"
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

    // Batched rendering (integrators/batch.h), of prepared integrators: many paths at once,
    // with the same estimate for every camera sample as Li() (the same random numbers, in
    // the same order). The renderer uses it wherever the integrator accepts the scene.

    /// Empty if renderBatch() can render `scene`; else what it does not support, for the
    /// log line of the renderer falling back to Li().
    virtual std::string batchRefusal(const Scene &) const { return "this integrator"; }
    /// Working memory for renderBatch() on one thread.
    virtual std::unique_ptr<BatchWorkspace> newBatchWorkspace(const Sampler &) const { return nullptr; }
    /// Takes every camera sample of the queue.
    virtual void renderBatch(const Scene &, CameraSampleQueue &, BatchWorkspace &) const {}
};

using IntegratorPtr = std::shared_ptr<const Integrator>;

}  // namespace musa
