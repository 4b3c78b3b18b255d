// One render's settings, merged from where they can be said. Precedence, highest first:
//   1. the overrides: the command line's --spp, --seed, --resolution, --crop, --threads,
//      or the same fields set through the job API;
//   2. a checkpoint being resumed: its seed (a different --seed is an error, not an
//      override: the samples would not continue the same streams), and for a part of a
//      render (--samples) its sample range and spp;
//   3. the scene file: its sampler's "samples", its camera's "resolution";
//   4. the defaults: 1 spp, 512x512, seed kDefaultSeed (53, darts'), the whole image, all
//      hardware threads.
#pragma once
#include <string>
#include "render/film.h"
#include "render/render_settings.h"

namespace musa {

class Scene;

/// What a front end may set; a field left at its default is not set.
struct RenderOverrides {
    int spp = -1;               ///< -1: not set
    long long seed = -1;        ///< -1: not set
    int width = 0, height = 0;  ///< 0: not set
    bool crop = false;          ///< set: [cropX0, cropX1) x [cropY0, cropY1)
    int cropX0 = 0, cropY0 = 0, cropX1 = 0, cropY1 = 0;
    /// Set (sampleEnd > 0): render only sample indices [sampleBegin, sampleEnd) of the
    /// spp (job/merge.h).
    int sampleBegin = 0, sampleEnd = 0;
};

/// How the render runs, which does not change its image.
struct RenderControls {
    int threads = 0;
    bool batched = true;  ///< RenderSettings::batched
    bool quiet = false;
    const std::atomic<bool> *cancel = nullptr;
    double checkpointSeconds = 0;
    std::function<void(const Film &)> checkpoint;
};

/// A one-line std::invalid_argument for overrides or controls out of range, before any
/// scene is read.
void checkSettings(const RenderOverrides &o, const RenderControls &c);

/// The settings of a render of `scene` (a checkpoint's record when resuming, else null),
/// by the precedence above; a one-line std::invalid_argument for values out of range
/// (naming the option).
RenderSettings mergeSettings(const Scene &scene, const RenderOverrides &o, const RenderControls &c,
                             const RenderRecord *resumed);

}  // namespace musa
