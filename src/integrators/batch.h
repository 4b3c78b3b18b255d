// What a batched integrator (Integrator::renderBatch) is given: a queue of camera samples
// to take, and per-thread working memory. Such an integrator carries many paths at once
// and traces their rays together, in Embree's packets; the renderer hands it the camera
// samples of a tile and gets each estimate back by its id, so the film adds them in the
// one-path loop's order whatever order they were taken in.
#pragma once
#include <cstdint>
#include "core/color.h"
#include "core/vector.h"
#include "samplers/sampler.h"

namespace musa {

/// The camera samples a batched render takes (the renderer's side of it).
class CameraSampleQueue {
public:
    virtual ~CameraSampleQueue() = default;
    /// Starts the next camera sample for path slot `lane` in its sampler (startPixelSample
    /// and the camera's draws) and gives its ray and id; false when none is left. A lane is
    /// given the samples of one pixel in turn while that pixel has any left, so what its
    /// sampler keeps per pixel is reused.
    virtual bool next(uint32_t lane, Sampler &sampler, Ray &ray, uint32_t &id) = 0;
    /// The estimate of sample `id`.
    virtual void finish(uint32_t id, const Color3 &L) = 0;
};

/// An integrator's working memory for batched rendering on one thread (its paths' states
/// and samplers), made once per worker and reused for every tile.
class BatchWorkspace {
public:
    virtual ~BatchWorkspace() = default;
};

}  // namespace musa
