#include "render/renderer.h"
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include "integrators/integrator.h"
#include "render/progress.h"
#include "scene/scene.h"

namespace musa {

namespace {
constexpr int kTile = 16;
}

Image render(const Scene &scene, const RenderOptions &opts, RenderStats &stats) {
    const Camera &cam = scene.camera;
    int x0 = std::max(0, opts.cropX0), y0 = std::max(0, opts.cropY0);
    int x1 = opts.cropX1 < 0 ? cam.width() : std::min(cam.width(), opts.cropX1);
    int y1 = opts.cropY1 < 0 ? cam.height() : std::min(cam.height(), opts.cropY1);
    int w = std::max(0, x1 - x0), h = std::max(0, y1 - y0);
    Image img(w, h);
    int tilesX = (w + kTile - 1) / kTile, tilesY = (h + kTile - 1) / kTile;
    size_t nTiles = size_t(tilesX) * tilesY;
    stats = RenderStats();
    stats.tilesTotal = nTiles;
    const int spp = scene.sampler->samplesPerPixel();
    scene.integrator->preprocess(scene);

    Progress progress(nTiles, opts.quiet);
    std::atomic<uint64_t> rays{0}, invalid{0}, samples{0};
    std::atomic<size_t> tilesDone{0};
    std::atomic<size_t> firstInvalid{SIZE_MAX};  // pixel index in the output image
    tbb::enumerable_thread_specific<std::unique_ptr<Sampler>> samplers([&] { return scene.sampler->clone(); });

    auto renderTile = [&](size_t tile) {
        if (opts.cancel && opts.cancel->load(std::memory_order_relaxed)) return;
        Sampler &sampler = *samplers.local();
        uint64_t raysBefore = EmbreeScene::rayCount;
        uint64_t bad = 0;
        int tx = int(tile % size_t(tilesX)) * kTile, ty = int(tile / size_t(tilesX)) * kTile;
        bool stopped = false;
        for (int py = ty; py < std::min(ty + kTile, h) && !stopped; ++py)
            for (int px = tx; px < std::min(tx + kTile, w); ++px) {
                // An interrupt stops at the next pixel; the rest of the tile stays black.
                if (opts.cancel && opts.cancel->load(std::memory_order_relaxed)) {
                    stopped = true;
                    break;
                }
                int x = px + x0, y = py + y0;
                Color3 sum(0);
                for (int s = 0; s < spp; ++s) {
                    sampler.startPixelSample(x, y, s);
                    Vec2f film = Vec2f(float(x), float(y)) + sampler.next2D();
                    Vec2f lens = sampler.next2D();
                    Ray ray = cam.generateRay(film, lens);
                    Color3 L = scene.integrator->Li(scene, sampler, ray);
                    if (!L.isFinite() || L.r < 0 || L.g < 0 || L.b < 0) {
                        ++bad;  // dropped: counts as black, so the estimate stays consistent
                        size_t idx = size_t(py) * size_t(w) + size_t(px), cur = firstInvalid.load();
                        while (idx < cur && !firstInvalid.compare_exchange_weak(cur, idx)) {
                        }
                        continue;
                    }
                    sum += L;
                }
                img.at(px, py) = sum / float(spp);
            }
        size_t pixels = size_t(std::min(kTile, w - tx)) * size_t(std::min(kTile, h - ty));
        rays += EmbreeScene::rayCount - raysBefore;
        invalid += bad;
        if (stopped) return;
        samples += pixels * size_t(spp);
        ++tilesDone;
        progress.advance(1, pixels * size_t(spp));
    };

    int threads = opts.threads > 0 ? opts.threads : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, nTiles, 1), [&](const tbb::blocked_range<size_t> &r) {
            for (size_t t = r.begin(); t != r.end(); ++t) renderTile(t);
        });
    });
    progress.finish();
    stats.seconds = progress.elapsed();
    stats.rays = rays;
    stats.samples = samples;
    stats.invalidSamples = invalid;
    if (firstInvalid != SIZE_MAX) {
        stats.firstInvalidX = int(firstInvalid % size_t(w)) + x0;
        stats.firstInvalidY = int(firstInvalid / size_t(w)) + y0;
    }
    stats.tilesDone = tilesDone;
    stats.interrupted = tilesDone < nTiles;
    return img;
}

}  // namespace musa
