// The render loop: image tiles rendered in parallel (oneTBB), each pixel from its own
// sample stream, so the result does not depend on the thread count. Samples go into a
// Film in passes; between passes the film can be checkpointed.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include "core/image.h"
#include "render/film.h"

namespace musa {

class Scene;
class Camera;

struct RenderOptions {
    int threads = 0;  ///< 0 = all hardware threads
    bool quiet = false;
    /// Pixel window [x0, x1) x [y0, y1) to render; the output image is that window.
    int cropX0 = 0, cropY0 = 0, cropX1 = -1, cropY1 = -1;
    /// Set (e.g. by a SIGINT handler) to stop early: no new tile starts, tiles in flight
    /// finish their pass, and the film keeps every sample taken.
    const std::atomic<bool> *cancel = nullptr;
    /// If set, called between passes whenever `checkpointSeconds` have passed since the
    /// last call; passes are then sized to take about half that time.
    std::function<void(const Film &)> checkpoint;
    double checkpointSeconds = 0;
};

struct RenderStats {
    double seconds = 0;
    uint64_t samples = 0;         ///< camera samples taken in this run
    uint64_t rays = 0;            ///< rays traced (camera, bounce and shadow)
    /// Of which any-hit (occlusion) queries: shadow rays through empty space. Shadow rays
    /// that cross medium boundaries are traced as closest-hit queries, surface by surface.
    uint64_t shadowRays = 0;
    uint64_t invalidSamples = 0;  ///< NaN / infinite / negative samples dropped
    int firstInvalidX = -1, firstInvalidY = -1;  ///< a pixel (the first in scan order) with one
    bool interrupted = false;     ///< stopped before every pixel had the sampler's spp
    int passes = 0;
};

/// The film for the camera image, or for the crop window of `opts`.
Film makeFilm(const Camera &camera, const RenderOptions &opts);

/// Adds samples to `film` until every pixel has the sampler's spp (a fresh film, or one
/// read from a checkpoint). Pixels keep the samples they have; the same pixel and sample
/// index always give the same value.
void render(const Scene &scene, const RenderOptions &opts, Film &film, RenderStats &stats);

/// Renders a fresh film and returns its mean image.
Image render(const Scene &scene, const RenderOptions &opts, RenderStats &stats);

}  // namespace musa
