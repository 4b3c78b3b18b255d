// The render loop: image tiles rendered in parallel (oneTBB), each pixel from its own
// sample stream, so the result does not depend on the thread count.
#pragma once
#include <atomic>
#include <cstdint>
#include "core/image.h"

namespace musa {

class Scene;

struct RenderOptions {
    int threads = 0;  ///< 0 = all hardware threads
    bool quiet = false;
    /// Pixel window [x0, x1) x [y0, y1) to render; the output image is that window.
    int cropX0 = 0, cropY0 = 0, cropX1 = -1, cropY1 = -1;
    /// Set (e.g. by a SIGINT handler) to stop early; finished tiles are kept.
    const std::atomic<bool> *cancel = nullptr;
};

struct RenderStats {
    double seconds = 0;
    uint64_t samples = 0;         ///< camera samples taken
    uint64_t rays = 0;            ///< rays traced (camera, bounce and shadow)
    uint64_t invalidSamples = 0;  ///< NaN / infinite / negative samples dropped
    int firstInvalidX = -1, firstInvalidY = -1;  ///< a pixel (the first in scan order) with one
    bool interrupted = false;
    size_t tilesDone = 0, tilesTotal = 0;
};

/// Renders the scene with its sampler's spp. Pixels of unfinished tiles stay black.
Image render(const Scene &scene, const RenderOptions &opts, RenderStats &stats);

}  // namespace musa
