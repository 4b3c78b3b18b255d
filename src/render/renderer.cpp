#include "render/renderer.h"
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <xmmintrin.h>
#include <vector>
#include "integrators/integrator.h"
#include "render/parallel.h"
#include "render/progress.h"
#include "render/tile_queue.h"
#include "samplers/sampler.h"
#include "scene/loaded_scene.h"
#include "scene/scene.h"

namespace musa {

uint32_t passEnd(uint32_t s) {
    constexpr uint32_t kMaxPass = 16;
    return s < kMaxPass ? std::bit_ceil(s + 1) : (s / kMaxPass + 1) * kMaxPass;
}

namespace {
constexpr int kTile = 16;
constexpr int kMaxFilms = 4;
}

Film makeFilm(const Scene &scene, const RenderSettings &s) { return makeFilm(renderCamera(scene, s), s); }

Film makeFilm(const Camera &cam, const RenderSettings &opts) {
    int x0 = std::max(0, opts.cropX0), y0 = std::max(0, opts.cropY0);
    int x1 = opts.cropX1 < 0 ? cam.width() : std::min(cam.width(), opts.cropX1);
    int y1 = opts.cropY1 < 0 ? cam.height() : std::min(cam.height(), opts.cropY1);
    return Film(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
}

namespace {

/// The loop every render runs, of the colour or of auxiliary outputs: tiles of the films'
/// window in parallel, in the passes of the plan (renderer.h), as pbrt-v4's waves: an
/// interrupted render has every pixel at about the same spp, and a tile in flight is never
/// long. Each pixel gets sample indices [begin, end) of the sampler's layout in index
/// order, each from its own sample stream, so neither threads nor passes change a pixel.
/// `estimate(sampler, ray, negative, px)` adds one camera sample to each film's
/// PixelSamples px[k] and returns the samples it dropped.
/// A worker's state: its sampler, and for batched rendering the integrator's workspace.
struct Worker {
    std::unique_ptr<Sampler> sampler;
    std::unique_ptr<BatchWorkspace> batch;
};

/// Adds estimate L to a pixel's samples; false (and a black sample) if it is not a
/// valid radiance (NaN, infinite or negative).
bool addSample(PixelSamples &px, const Color3 &L, bool negative) {
    if (!L.isFinite() || L.r < 0 || L.g < 0 || L.b < 0) {
        px.addBlack(negative);
        return false;
    }
    px.add(L, negative);
    return true;
}

/// Sets the x87/SSE control word to flush denormal results and operands to zero (as
/// Embree asks of the threads that trace rays) while it lives, then restores it.
class FlushDenormals {
public:
    FlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | kFlushToZero | kDenormalsAreZero); }
    ~FlushDenormals() { _mm_setcsr(saved_); }
    FlushDenormals(const FlushDenormals &) = delete;
    FlushDenormals &operator=(const FlushDenormals &) = delete;

private:
    static constexpr unsigned kFlushToZero = 0x8000, kDenormalsAreZero = 0x0040;
    unsigned saved_;
};

/// `batch`, if set, renders the colour with its renderBatch (the scene's); else
/// `estimate` takes each camera sample.
template <class Estimate>
void runPasses(const RenderSettings &opts, const Camera &cam, const Sampler &prototype, uint32_t begin, uint32_t end,
               const std::vector<Film *> &films, bool signedWeights, RenderStats &stats, const Estimate &estimate,
               const Integrator *batch = nullptr, const Scene *scene = nullptr) {
    Film &film = *films[0];
    const int w = film.width(), h = film.height(), x0 = film.x0(), y0 = film.y0();
    const int tilesX = (w + kTile - 1) / kTile, tilesY = (h + kTile - 1) / kTile;
    const size_t nTiles = size_t(tilesX) * tilesY;
    const uint32_t spp = end - begin;  // the samples each pixel gets
    stats = RenderStats();
    if (signedWeights)
        for (Film *f : films) f->allowNegativeWeights();

    uint64_t remaining = 0;
    for (size_t i = 0; i < film.pixelCount(); ++i) remaining += spp - std::min(spp, film.count(i));
    Progress progress(remaining, opts.quiet);
    std::atomic<uint64_t> rays{0}, shadowRays{0}, invalid{0}, samples{0};
    std::atomic<size_t> firstInvalid{SIZE_MAX};  // pixel index in the film
    auto cancelled = [&] { return opts.cancel && opts.cancel->load(std::memory_order_relaxed); };

    // Every pixel of the tile gets samples up to index `until` (exclusive), summed from
    // zero and then added to the film's sums.
    auto noteInvalid = [&](size_t i) {
        size_t cur = firstInvalid.load();
        while (i < cur && !firstInvalid.compare_exchange_weak(cur, i)) {
        }
    };
    // The batched form: the tile's camera samples through the integrator's batch, then
    // added to each pixel in sample order, as the one-path loop adds them.
    auto renderBatchTile = [&](int tx, int ty, uint32_t until, Worker &worker, uint64_t &bad, uint64_t &taken) {
        thread_local std::vector<TileSample> samples;
        thread_local std::vector<Color3> L;
        thread_local std::vector<uint8_t> negative;
        samples.clear();
        for (int py = ty; py < std::min(ty + kTile, h); ++py)
            for (int px0 = tx; px0 < std::min(tx + kTile, w); ++px0) {
                size_t i = film.index(px0, py);
                for (uint32_t s = begin + film.count(i); s < until; ++s) samples.push_back({i, px0 + x0, py + y0, s});
            }
        L.resize(samples.size());
        negative.resize(samples.size());
        TileQueue queue(cam, signedWeights, samples, L, negative);
        batch->renderBatch(*scene, queue, *worker.batch);
        for (size_t j = 0; j < samples.size();) {
            const size_t i = samples[j].i;
            PixelSamples px;
            uint64_t badHere = 0;
            for (; j < samples.size() && samples[j].i == i; ++j) badHere += !addSample(px, L[j], negative[j]);
            if (badHere) {
                bad += badHere;
                noteInvalid(i);
            }
            film.add(i, px);
        }
        taken += samples.size();
    };
    auto renderTile = [&](size_t tile, uint32_t until, Worker &worker) {
        if (cancelled()) return;
        FlushDenormals ftz;
        uint64_t raysBefore = EmbreeScene::rayCount, shadowBefore = EmbreeScene::shadowRayCount;
        uint64_t bad = 0, taken = 0;
        PixelSamples px[kMaxFilms];
        Sampler &sampler = *worker.sampler;
        int tx = int(tile % size_t(tilesX)) * kTile, ty = int(tile / size_t(tilesX)) * kTile;
        if (worker.batch) renderBatchTile(tx, ty, until, worker, bad, taken);
        else for (int py = ty; py < std::min(ty + kTile, h); ++py)
            for (int px0 = tx; px0 < std::min(tx + kTile, w); ++px0) {
                int x = px0 + x0, y = py + y0;
                size_t i = film.index(px0, py);
                for (size_t k = 0; k < films.size(); ++k) px[k] = PixelSamples();
                uint64_t badHere = 0;
                for (uint32_t s = begin + film.count(i); s < until; ++s) {
                    sampler.startPixelSample(x, y, int(s));
                    bool negative = false;  // of weight -1 (a filter's negative lobe)
                    Vec2f filmPos = signedWeights ? cam.filter().filmPosition(x, y, sampler.next2D(), negative)
                                                  : cam.filter().filmPosition(x, y, sampler.next2D());
                    Vec2f lens = sampler.next2D();
                    badHere += estimate(sampler, cam.generateRay(filmPos, lens), negative, px);
                    ++taken;
                }
                if (badHere) {
                    bad += badHere;
                    noteInvalid(i);
                }
                for (size_t k = 0; k < films.size(); ++k) films[k]->add(i, px[k]);
            }
        rays += EmbreeScene::rayCount - raysBefore;
        shadowRays += EmbreeScene::shadowRayCount - shadowBefore;
        invalid += bad;
        samples += taken;
        progress.advance(taken, taken);
    };

    uint32_t done = begin + film.minCount();  // a sample index every pixel has reached
    double lastCheckpoint = 0;
    while (done < end && !cancelled()) {
        uint32_t until = std::min(end, passEnd(done));
        parallelFor<Worker>(
            nTiles, opts.threads,
            [&] {
                auto worker = std::make_shared<Worker>();
                worker->sampler = prototype.clone();
                if (batch) worker->batch = batch->newBatchWorkspace(prototype);
                return worker;
            },
            [&](size_t t, Worker &worker) { renderTile(t, until, worker); });
        ++stats.passes;
        if (cancelled()) break;
        done = until;
        if (opts.onPass && !opts.onPass(film, {done - begin, spp, stats.passes, progress.elapsed(), samples.load(), rays.load()})) break;
        if (opts.checkpoint && done < end && progress.elapsed() - lastCheckpoint >= opts.checkpointSeconds) {
            opts.checkpoint(film);
            lastCheckpoint = progress.elapsed();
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

}  // namespace

void render(const Scene &scene, const Integrator &loaded, const RenderSettings &opts, Film &film, RenderStats &stats) {
    const Camera cam = renderCamera(scene, opts);
    const std::unique_ptr<Sampler> prototype = renderSampler(scene, opts);
    const std::unique_ptr<const Integrator> prepared = loaded.prepare(scene);
    const Integrator &integrator = *prepared;
    const int spp = prototype->samplesPerPixel();
    const int end = opts.sampleEnd > 0 ? opts.sampleEnd : spp;
    if (opts.sampleBegin < 0 || opts.sampleBegin >= end || end > spp)
        throw std::invalid_argument("sample range " + std::to_string(opts.sampleBegin) + ":" + std::to_string(end) +
                                    " is not within 0:" + std::to_string(spp));
    const Integrator *batch = nullptr;
    if (opts.batched) {
        std::string refusal = integrator.batchRefusal(scene);
        if (refusal.empty())
            batch = &integrator;
        else if (!opts.quiet)
            std::fprintf(stderr, "musa: one path at a time: the batched renderer does not support %s yet\n",
                         refusal.c_str());
    }
    runPasses(
        opts, cam, *prototype, uint32_t(opts.sampleBegin), uint32_t(end), {&film}, cam.filter().hasNegativeLobes(),
        stats,
        [&](Sampler &sampler, const Ray &ray, bool negative, PixelSamples *px) -> uint64_t {
            return !addSample(px[0], integrator.Li(scene, sampler, ray), negative);
        },
        batch, &scene);
    stats.batched = batch != nullptr;
}

void renderAuxiliary(const Scene &scene, const RenderSettings &opts, int samples, const std::vector<Film *> &films,
                     const AuxiliaryEstimator &estimate) {
    if (films.empty() || films.size() > size_t(kMaxFilms)) throw std::invalid_argument("renderAuxiliary: 1 to 4 films");
    const Camera cam = renderCamera(scene, opts);
    std::unique_ptr<Sampler> prototype = renderSampler(scene, opts);
    // A sampler of fewer samples is laid out for `samples`: indices past its count would
    // not follow its pattern (a stratified or Sobol' one depends on it).
    if (prototype->samplesPerPixel() < samples) prototype->setSamplesPerPixel(samples);
    RenderSettings quiet = opts;
    quiet.quiet = true;
    quiet.onPass = nullptr;
    quiet.checkpoint = nullptr;
    RenderStats stats;
    runPasses(quiet, cam, *prototype, 0, uint32_t(samples), films, false, stats,
              [&](Sampler &sampler, const Ray &ray, bool, PixelSamples *px) -> uint64_t {
                  Color3 values[kMaxFilms];  // (per call: tiles run in parallel)
                  estimate(sampler, ray, values);
                  for (size_t k = 0; k < films.size(); ++k) px[k].add(values[k], false);
                  return 0;
              });
}

void render(const LoadedScene &loaded, const RenderSettings &s, Film &film, RenderStats &stats) {
    render(*loaded.scene, *loaded.integrator, s, film, stats);
}

Image render(const LoadedScene &loaded, const RenderSettings &opts, RenderStats &stats) {
    Film film = makeFilm(*loaded.scene, opts);
    render(loaded, opts, film, stats);
    return film.image();
}

}  // namespace musa
