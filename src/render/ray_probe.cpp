#include "render/ray_probe.h"
#include <atomic>
#include <chrono>
#include "core/rng.h"
#include "core/warp.h"
#include "render/parallel.h"
#include "scene/scene.h"

namespace musa {

RayProbeResult probeRayThroughput(const Scene &scene, uint64_t rays, int threads) {
    Bounds3 b = scene.bounds();
    RayProbeResult r;
    if (!b.valid() || !std::isfinite(b.lo.x + b.lo.y + b.lo.z + b.hi.x + b.hi.y + b.hi.z)) return r;
    constexpr uint64_t kChunk = 4096;
    size_t chunks = size_t((rays + kChunk - 1) / kChunk);
    std::atomic<uint64_t> hits{0};
    const EmbreeScene &accel = scene.accelerator();
    auto start = std::chrono::steady_clock::now();
    struct None {};
    parallelFor<None>(
        chunks, threads, [] { return std::make_shared<None>(); },
        [&](size_t c, None &) {
            PCG32 rng(977, c);
            uint64_t h = 0;
            for (uint64_t i = 0; i < kChunk; ++i) {
                Vec2f a = rng.next2D();
                float az = rng.nextFloat();
                Vec3f o(b.lo.x + a.x * (b.hi.x - b.lo.x), b.lo.y + a.y * (b.hi.y - b.lo.y),
                        b.lo.z + az * (b.hi.z - b.lo.z));
                Vec3f d = warp::squareToUniformSphere(rng.next2D());
                if (std::isfinite(accel.nearestHitDistance(Ray(o, d)))) ++h;
            }
            hits += h;
        });
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.rays = chunks * kChunk;
    r.hitFraction = double(hits) / double(r.rays);
    return r;
}

}  // namespace musa
