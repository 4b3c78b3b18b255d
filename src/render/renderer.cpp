#include "render/renderer.h"
#include <algorithm>
#include <cmath>
#include "integrators/integrator.h"
#include "render/parallel.h"
#include "render/progress.h"
#include "samplers/sampler.h"
#include "scene/scene.h"

namespace musa {

namespace {
constexpr int kTile = 16;
}

Film makeFilm(const Scene &scene, const RenderSettings &s) { return makeFilm(renderCamera(scene, s), s); }

Film makeFilm(const Camera &cam, const RenderSettings &opts) {
    int x0 = std::max(0, opts.cropX0), y0 = std::max(0, opts.cropY0);
    int x1 = opts.cropX1 < 0 ? cam.width() : std::min(cam.width(), opts.cropX1);
    int y1 = opts.cropY1 < 0 ? cam.height() : std::min(cam.height(), opts.cropY1);
    return Film(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
}

void render(const Scene &scene, const RenderSettings &opts, Film &film, RenderStats &stats) {
    const Camera cam = renderCamera(scene, opts);
    const std::unique_ptr<Sampler> prototype = renderSampler(scene, opts);
    const int w = film.width(), h = film.height(), x0 = film.x0(), y0 = film.y0();
    const int tilesX = (w + kTile - 1) / kTile, tilesY = (h + kTile - 1) / kTile;
    const size_t nTiles = size_t(tilesX) * tilesY;
    const uint32_t spp = uint32_t(prototype->samplesPerPixel());
    stats = RenderStats();
    scene.integrator->preprocess(scene);
    const bool signedWeights = cam.filter().hasNegativeLobes();
    if (signedWeights) film.allowNegativeWeights();

    uint64_t remaining = 0;
    for (size_t i = 0; i < film.pixelCount(); ++i) remaining += spp - std::min(spp, film.count(i));
    Progress progress(remaining, opts.quiet);
    std::atomic<uint64_t> rays{0}, shadowRays{0}, invalid{0}, samples{0};
    std::atomic<size_t> firstInvalid{SIZE_MAX};  // pixel index in the film
    auto cancelled = [&] { return opts.cancel && opts.cancel->load(std::memory_order_relaxed); };

    // Every pixel of the tile gets samples up to index `passEnd` (exclusive).
    auto renderTile = [&](size_t tile, uint32_t passEnd, Sampler &sampler) {
        if (cancelled()) return;
        uint64_t raysBefore = EmbreeScene::rayCount, shadowBefore = EmbreeScene::shadowRayCount;
        uint64_t bad = 0, taken = 0;
        int tx = int(tile % size_t(tilesX)) * kTile, ty = int(tile / size_t(tilesX)) * kTile;
        for (int py = ty; py < std::min(ty + kTile, h); ++py)
            for (int px = tx; px < std::min(tx + kTile, w); ++px) {
                int x = px + x0, y = py + y0;
                size_t i = film.index(px, py);
                Color3 sum = film.sum(i), sumSq = film.sumSq(i);
                uint32_t s = film.count(i);
                NegativeSamples neg = film.negative(i);
                for (; s < passEnd; ++s) {
                    sampler.startPixelSample(x, y, int(s));
                    bool negative;  // of weight -1 (a filter's negative lobe)
                    Vec2f filmPos = cam.filter().filmPosition(x, y, sampler.next2D(), negative);
                    neg.count += negative;
                    Vec2f lens = sampler.next2D();
                    Ray ray = cam.generateRay(filmPos, lens);
                    Color3 L = scene.integrator->Li(scene, sampler, ray);
                    ++taken;
                    if (!L.isFinite() || L.r < 0 || L.g < 0 || L.b < 0) {
                        ++bad;  // dropped: counts as black (of its weight), so the estimate stays consistent
                        size_t cur = firstInvalid.load();
                        while (i < cur && !firstInvalid.compare_exchange_weak(cur, i)) {
                        }
                        continue;
                    }
                    if (negative) {
                        sum = sum - L;
                        neg.sum += L;
                    } else {
                        sum += L;
                    }
                    sumSq += L * L;
                }
                film.sum(i) = sum;
                if (signedWeights) film.setNegative(i, neg);
                film.sumSq(i) = sumSq;
                film.count(i) = std::max(film.count(i), passEnd);
            }
        rays += EmbreeScene::rayCount - raysBefore;
        shadowRays += EmbreeScene::shadowRayCount - shadowBefore;
        invalid += bad;
        samples += taken;
        progress.advance(taken, taken);
    };

    uint32_t done = film.minCount();
    double lastCheckpoint = 0;
    // Passes (waves) of 1, 2, 4, ... up to 64 spp, as pbrt-v4: an interrupted render has
    // every pixel at about the same spp, and a tile in flight is never long. With
    // checkpoints, passes are sized from the measured speed to fit the interval.
    uint32_t passSpp = 1;
    while (done < spp && !cancelled()) {
        uint32_t passEnd = std::min(spp, done + passSpp);
        double passStart = progress.elapsed();
        parallelFor<Sampler>(
            nTiles, opts.threads, [&] { return std::shared_ptr<Sampler>(prototype->clone()); },
            [&](size_t t, Sampler &sampler) { renderTile(t, passEnd, sampler); });
        ++stats.passes;
        if (cancelled()) break;
        double passSeconds = progress.elapsed() - passStart;
        uint32_t passTaken = passEnd - done;
        done = passEnd;
        if (opts.onPass && !opts.onPass(film, {done, spp, stats.passes, progress.elapsed(), samples.load()})) break;
        constexpr uint32_t kMaxPass = 64;
        if (opts.checkpoint && done < spp) {
            if (progress.elapsed() - lastCheckpoint >= opts.checkpointSeconds) {
                opts.checkpoint(film);
                lastCheckpoint = progress.elapsed();
            }
            double perSpp = std::max(passSeconds, 1e-6) / double(passTaken);
            double want = std::max(0.5 * opts.checkpointSeconds, 1e-3) / perSpp;
            passSpp = uint32_t(std::clamp(want, 1.0, double(kMaxPass)));
        } else {
            passSpp = std::min(kMaxPass, 2 * passSpp);
        }
    }
    progress.finish();
    stats.seconds = progress.elapsed();
    stats.rays = rays;
    stats.shadowRays = shadowRays;
    stats.samples = samples;
    stats.invalidSamples = invalid;
    if (firstInvalid != SIZE_MAX) {
        stats.firstInvalidX = int(firstInvalid % size_t(w)) + x0;
        stats.firstInvalidY = int(firstInvalid / size_t(w)) + y0;
    }
    stats.interrupted = film.minCount() < spp;
}

Image render(const Scene &scene, const RenderSettings &opts, RenderStats &stats) {
    Film film = makeFilm(scene, opts);
    render(scene, opts, film, stats);
    return film.image();
}

}  // namespace musa
