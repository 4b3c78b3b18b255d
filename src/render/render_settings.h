// What one render makes and how it runs: the image's size, window, samples and seed, the
// threads and pass plan, and the controls a front end holds (cancel, a callback after
// each pass, checkpoints). A field left at its "scene's" value takes what the loaded
// scene says; job/settings.h merges a scene file, a checkpoint and overrides into one.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

namespace musa {

class Camera;
class Film;
class Sampler;
class Scene;

/// What the renderer reports after each pass.
struct PassReport {
    uint32_t sppDone = 0;    ///< every pixel of the film has at least this many samples
    uint32_t sppTotal = 0;   ///< the samples per pixel this render takes (of its sample range)
    int pass = 0;            ///< passes done, this one included
    double elapsed = 0;      ///< seconds since the render started
    uint64_t samples = 0;    ///< camera samples taken so far in this run
    uint64_t rays = 0;       ///< rays traced so far in this run (shadow rays included)
};

struct RenderSettings {
    int spp = 0;                 ///< samples per pixel; 0: the scene's sampler's
    /// The sample indices [sampleBegin, sampleEnd) to take of each pixel's spp (a part of
    /// the render, which `musa merge` adds to the others); sampleEnd 0: to spp. Each
    /// sample is the one the whole render would take at that index.
    int sampleBegin = 0, sampleEnd = 0;
    long long seed = -1;         ///< -1: the scene's sampler's (kDefaultSeed, darts' 53)
    int width = 0, height = 0;   ///< image size; 0: the camera's (the field of view is kept)
    /// Pixel window [x0, x1) x [y0, y1) to render; the output image is that window. -1:
    /// to the image's edge.
    int cropX0 = 0, cropY0 = 0, cropX1 = -1, cropY1 = -1;
    int threads = 0;  ///< 0 = all hardware threads
    /// Many paths at once, their rays in packets, where the integrator supports the scene
    /// (integrators/batch.h); false: one path at a time. The same image either way, up to
    /// rounding.
    bool batched = true;
    bool quiet = false;
    /// Set (e.g. by a SIGINT handler) to stop early: no new tile starts, tiles in flight
    /// finish their pass, and the film keeps every sample taken.
    const std::atomic<bool> *cancel = nullptr;
    /// Called after every pass with the film as it is (its mean is the image so far);
    /// returning false stops the render there, as cancel does.
    std::function<bool(const Film &, const PassReport &)> onPass;
    /// If set, called between passes whenever `checkpointSeconds` have passed since the
    /// last call. (Passes follow the pass plan whatever the time: render/renderer.h.)
    std::function<void(const Film &)> checkpoint;
    double checkpointSeconds = 0;
};

/// The camera a render with these settings looks through: the scene's, at their size.
Camera renderCamera(const Scene &scene, const RenderSettings &s);
/// The sampler it draws from: the scene's, at their spp and seed.
std::unique_ptr<Sampler> renderSampler(const Scene &scene, const RenderSettings &s);

}  // namespace musa
