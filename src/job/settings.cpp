#include "job/settings.h"
#include <stdexcept>
#include "cameras/camera.h"
#include "samplers/sampler.h"
#include "scene/scene.h"

namespace musa {

void checkSettings(const RenderOverrides &o, const RenderControls &c) {
    if (o.spp == 0 || o.spp < -1 || o.spp > (1 << 24))
        throw std::invalid_argument("--spp: expected 1 to 16777216, got " + std::to_string(o.spp));
    if (c.threads < 0 || c.threads > 1024) throw std::invalid_argument("--threads: expected 0 to 1024");
    if (!(c.checkpointSeconds >= 0) || c.checkpointSeconds > 1e7)
        throw std::invalid_argument("--checkpoint: expected a number of seconds >= 0");
}

RenderSettings mergeSettings(const Scene &scene, const RenderOverrides &o, const RenderControls &c,
                             const RenderRecord *resumed) {
    checkSettings(o, c);
    RenderSettings s;
    const bool resumedPart = resumed && resumed->partial();
    s.spp = o.spp > 0 ? o.spp : resumedPart ? resumed->targetSpp : scene.sampler->samplesPerPixel();
    if (o.sampleEnd != 0) {
        if (o.sampleBegin < 0 || o.sampleBegin >= o.sampleEnd || o.sampleEnd > s.spp)
            throw std::invalid_argument("--samples: expected A:B with 0 <= A < B <= " + std::to_string(s.spp) +
                                        " (the spp), got " + std::to_string(o.sampleBegin) + ":" +
                                        std::to_string(o.sampleEnd));
        s.sampleBegin = o.sampleBegin;
        s.sampleEnd = o.sampleEnd;
    } else if (resumedPart && resumed->end() <= s.spp) {
        s.sampleBegin = resumed->sampleBegin;
        s.sampleEnd = resumed->end();
    }
    s.seed = o.seed >= 0 ? o.seed : resumed ? (long long)resumed->seed : (long long)scene.sampler->seed();
    if (o.width || o.height) {
        if (o.width < 1 || o.height < 1 || o.width > kMaxResolution || o.height > kMaxResolution)
            throw std::invalid_argument("--resolution: expected WxH with 1 to 16384 per side, got " + std::to_string(o.width) +
                                     "x" + std::to_string(o.height));
        s.width = o.width;
        s.height = o.height;
    } else {
        s.width = scene.camera.width();
        s.height = scene.camera.height();
    }
    if (o.crop) {
        if (o.cropX0 < 0 || o.cropY0 < 0 || o.cropX0 >= o.cropX1 || o.cropY0 >= o.cropY1 || o.cropX1 > s.width ||
            o.cropY1 > s.height)
            throw std::invalid_argument("--crop: expected X0,Y0,X1,Y1 inside the " + std::to_string(s.width) + "x" +
                                     std::to_string(s.height) + " image with X0<X1, Y0<Y1, got " +
                                     std::to_string(o.cropX0) + "," + std::to_string(o.cropY0) + "," +
                                     std::to_string(o.cropX1) + "," + std::to_string(o.cropY1));
        s.cropX0 = o.cropX0;
        s.cropY0 = o.cropY0;
        s.cropX1 = o.cropX1;
        s.cropY1 = o.cropY1;
    }
    s.threads = c.threads;
    s.quiet = c.quiet;
    s.batched = c.batched;
    s.cancel = c.cancel;
    s.checkpoint = c.checkpoint;
    s.checkpointSeconds = c.checkpoint ? c.checkpointSeconds : 0;
    return s;
}

}  // namespace musa
