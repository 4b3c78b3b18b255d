// The render loop: image tiles rendered in parallel (oneTBB), each pixel from its own
// sample stream, so the result does not depend on the thread count. Samples go into a
// Film in passes; between passes the film can be checkpointed.
//
// The pass plan is fixed by sample index, whatever the time, the threads or where a
// render was stopped: passes end at indices 1, 2, 4, 8, 16 and then at every multiple
// of 16 (passEnd). Each pass sums its samples per pixel from zero and then adds that sum
// to the film's (Film::add). So a render resumed from a checkpoint ends bit for bit as
// one run straight through; and parts of a render (sample ranges) merged in order give,
// bit for bit, the film of the whole render where every part after the first is one pass
// of the plan (a part [16k, 16k + 16), say), and otherwise the same up to float rounding.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>
#include "core/image.h"
#include "render/film.h"
#include "render/render_settings.h"

namespace musa {

class Scene;
class Integrator;
struct LoadedScene;
class Camera;
class Sampler;
struct Ray;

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
    bool batched = false;         ///< the batched renderer took the samples (integrators/batch.h)
};

/// The end of the pass of the plan that sample index `s` falls in.
uint32_t passEnd(uint32_t s);

/// The film for the whole image of `camera`, or for the crop window of `s`.
Film makeFilm(const Camera &camera, const RenderSettings &s);
/// The film of a render of `scene` with settings `s` (their size and window).
Film makeFilm(const Scene &scene, const RenderSettings &s);

/// Adds samples to `film` until every pixel has the settings' samples (sample indices
/// [sampleBegin, sampleEnd) of spp; a fresh film, or one read from a checkpoint of the
/// same range), estimated by `integrator` (prepared for the scene first: the
/// integrator is not changed, nor is the scene). Pixels keep the samples they have; the
/// same pixel and sample index always give the same value.
void render(const Scene &scene, const Integrator &integrator, const RenderSettings &s, Film &film, RenderStats &stats);
/// The same with the integrator the scene file asked for.
void render(const LoadedScene &loaded, const RenderSettings &s, Film &film, RenderStats &stats);

/// What one camera sample computes for auxiliary outputs: a value per film, into out[k].
using AuxiliaryEstimator = std::function<void(Sampler &, const Ray &, Color3 *out)>;

/// Renders auxiliary outputs (the denoiser's features, say) through the renderer's own
/// pass and tile loop: `samples` camera samples per pixel of each film (the first ones of
/// the settings' sampler, laid out for at least that many), each adding estimate's k-th
/// value to films[k] (one to four, of one window). Samples weigh 1 whatever the filter.
void renderAuxiliary(const Scene &scene, const RenderSettings &s, int samples, const std::vector<Film *> &films,
                     const AuxiliaryEstimator &estimate);

/// Renders a fresh film and returns its mean image.
Image render(const LoadedScene &loaded, const RenderSettings &s, RenderStats &stats);

}  // namespace musa
