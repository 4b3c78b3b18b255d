#include "render/ray_probe.h"
#include <algorithm>
#include <atomic>
#include <chrono>
#include <vector>
#include "core/rng.h"
#include "core/warp.h"
#include "render/parallel.h"
#include "scene/scene.h"

namespace musa {

RayProbeResult probeRayThroughput(const Scene &scene, uint64_t rays, int threads, RayQuery query, bool packets) {
    Bounds3 b = scene.bounds();
    RayProbeResult r;
    if (!b.valid() || !std::isfinite(b.lo.x + b.lo.y + b.lo.z + b.hi.x + b.hi.y + b.hi.z)) return r;
    constexpr uint64_t kChunk = 4096;
    constexpr int kPacket = EmbreeScene::kPacket;
    static_assert(kChunk % kPacket == 0);
    size_t chunks = size_t((rays + kChunk - 1) / kChunk);
    // The rays are drawn before the clock starts (a pool of up to 256 chunks, reused in
    // turn), so the figure is Embree's alone.
    size_t poolChunks = std::min<size_t>(chunks, 256);
    std::vector<Ray> pool(poolChunks * kChunk);
    struct None {};
    auto noState = [] { return std::make_shared<None>(); };
    parallelFor<None>(poolChunks, threads, noState, [&](size_t c, None &) {
        PCG32 rng(977, c);
        for (uint64_t i = 0; i < kChunk; ++i) {
            Vec2f a = rng.next2D();
            float az = rng.nextFloat();
            Vec3f o(b.lo.x + a.x * (b.hi.x - b.lo.x), b.lo.y + a.y * (b.hi.y - b.lo.y), b.lo.z + az * (b.hi.z - b.lo.z));
            pool[c * kChunk + i] = Ray(o, warp::squareToUniformSphere(rng.next2D()));
        }
    });
    std::atomic<uint64_t> hits{0};
    const EmbreeScene &accel = scene.accelerator();
    auto start = std::chrono::steady_clock::now();
    parallelFor<None>(chunks, threads, noState, [&](size_t c, None &) {
        const Ray *batch = &pool[(c % poolChunks) * kChunk];
        uint64_t h = 0;
        float t[kPacket];
        bool blocked[kPacket];
        for (uint64_t i = 0; i < kChunk; i += kPacket, batch += kPacket) {
            if (packets && query == RayQuery::Closest) {
                accel.nearestHitDistances(batch, t);
                for (float x : t) h += std::isfinite(x);
            } else if (packets) {
                accel.occluded(batch, blocked);
                for (bool x : blocked) h += x;
            } else {
                for (int k = 0; k < kPacket; ++k)
                    h += query == RayQuery::Closest ? std::isfinite(accel.nearestHitDistance(batch[k])) : accel.occluded(batch[k]);
            }
        }
        hits += h;
    });
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.rays = chunks * kChunk;
    r.hitFraction = double(hits) / double(r.rays);
    return r;
}

}  // namespace musa
