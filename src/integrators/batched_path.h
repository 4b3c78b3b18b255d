// The batched path loop: each worker carries a few hundred paths at once through the
// bounce loop in stages, so their rays are traced together in Embree's packets (16 rays
// wide where the machine has AVX-512, else 8; EmbreeScene::packetWidth):
//   1. refill: lanes without a path take the queue's next camera samples;
//   2. intersect: the rays of all live paths, in packets;
//   3. shade: the hits, ordered by material so each material's lanes run together,
//      through the same steps as the one-path loop (integrators/path_core.h); a light
//      sample's shadow ray is recorded, not traced (where shadows cross media and
//      pass-through surfaces, its transmittance is still found at once, ray by ray);
//   4. shadows: the recorded shadow rays, in packets; unblocked samples add their light;
//   5. compact: finished paths hand their estimate to the queue and free their lanes.
// Each path has its own sampler, started by the queue for its camera sample, and draws
// exactly what the one-path loop draws in the same order: the estimates are the same up
// to Embree's packet and single-ray kernels rounding a hit differently (and, with several
// light samples at a vertex, to the order their values are summed in).
#pragma once
#include <algorithm>
#include <memory>
#include <string>
#include <vector>
#include "integrators/batch.h"
#include "integrators/path_core.h"

namespace musa {

template <class Strategy>
class BatchedPath {
public:
    /// Paths per worker: enough to fill packets after most paths have ended, few enough
    /// that the lanes' states and hits (about 0.5 kB each) stay in the core's L2.
    static constexpr size_t kLanes = 256;

    static std::unique_ptr<BatchWorkspace> workspace(const Sampler &prototype) {
        auto w = std::make_unique<Workspace>();
        for (size_t k = 0; k < kLanes; ++k) w->samplers.push_back(prototype.clone());
        w->paths.resize(kLanes);
        w->ids.resize(kLanes);
        w->events.resize(kLanes);
        w->hits.resize(kLanes);
        w->rays.resize(kLanes);
        w->shadowRays.reserve(kLanes);
        w->shadowLane.reserve(kLanes);
        w->shadowValue.reserve(kLanes);
        w->found.resize(kLanes);
        w->more.resize(kLanes);
        w->group.resize(kLanes);
        w->order.resize(kLanes);
        w->active.reserve(kLanes);
        w->next.reserve(kLanes);
        w->freeLanes.reserve(kLanes);
        return w;
    }

    static void render(const Scene &scene, const PathCore<Strategy> &core, CameraSampleQueue &queue,
                       BatchWorkspace &workspace) {
        Workspace &w = static_cast<Workspace &>(workspace);
        w.active.clear();
        w.freeLanes.clear();
        for (size_t k = kLanes; k-- > 0;) w.freeLanes.push_back(uint32_t(k));
        bool queueEmpty = false;
        for (;;) {
            // 1. Refill (each lane from its own pixel while it has samples left; neighbouring
            // pixels' camera rays side by side).
            bool allCamera = w.active.empty();
            while (!queueEmpty && !w.freeLanes.empty()) {
                const uint32_t lane = w.freeLanes.back();
                Ray ray;
                if (!queue.next(lane, *w.samplers[lane], ray, w.ids[lane])) {
                    queueEmpty = true;
                    break;
                }
                w.freeLanes.pop_back();
                w.paths[lane].start(ray, scene.cameraMedium);
                w.events[lane] = 0;
                w.active.push_back(lane);
            }
            const size_t n = w.active.size();
            if (n == 0) return;

            // 2. Intersect.
            for (size_t i = 0; i < n; ++i) w.rays[i] = w.paths[w.active[i]].ray;
            scene.intersect(w.rays.data(), n, w.hits.data(), w.found.data(), allCamera);

            // 3. Shade, material by material.
            byMaterial(w, n);
            w.shadowRays.clear();
            w.shadowLane.clear();
            w.shadowValue.clear();
            for (size_t o = 0; o < n; ++o) {
                const uint32_t i = w.order[o], lane = w.active[i];
                PathState &s = w.paths[lane];
                auto shadow = [&](const Ray &r, const Color3 &value) {
                    w.shadowRays.push_back(r);
                    w.shadowLane.push_back(lane);
                    w.shadowValue.push_back(s.beta * value);  // (the light sample comes before the throughput changes)
                    return Color3(0);  // for now: added once its packet shows it unblocked
                };
                w.more[i] = core.event(scene, *w.samplers[lane], s, w.found[i], w.hits[i], shadow) &&
                            ++w.events[lane] < PathCore<Strategy>::kMaxEvents;
            }

            // 4. Shadow rays.
            if (const size_t shadows = w.shadowRays.size()) {
                w.blocked.resize(shadows);
                scene.occluded(w.shadowRays.data(), shadows, w.blocked.data());
                for (size_t j = 0; j < shadows; ++j)
                    if (!w.blocked[j]) w.paths[w.shadowLane[j]].L += w.shadowValue[j];
            }

            // 5. Compact: live paths keep their order; finished ones free their lanes.
            w.next.clear();
            for (size_t i = 0; i < n; ++i) {
                const uint32_t lane = w.active[i];
                if (w.more[i]) {
                    w.next.push_back(lane);
                } else {
                    queue.finish(w.ids[lane], w.paths[lane].L);
                    w.freeLanes.push_back(lane);
                }
            }
            std::swap(w.active, w.next);
        }
    }

private:
    /// w.order: the positions 0..n-1 of the active list grouped by the material hit (misses
    /// as one more), groups in the order their materials first appear and each in list
    /// order: a counting sort over the few materials of a batch (past kGroups - 1
    /// distinct ones, the rest share one last group).
    static constexpr size_t kGroups = 32;
    static void byMaterial(auto &w, size_t n) {
        const Material *keys[kGroups];
        uint32_t start[kGroups + 1] = {};
        size_t groups = 0;
        for (size_t i = 0; i < n; ++i) {
            const Material *m = w.found[i] ? w.hits[i].material : nullptr;
            size_t g = 0;
            while (g < groups && keys[g] != m) ++g;
            if (g == groups) {
                if (groups < kGroups - 1) keys[groups++] = m;
                else g = kGroups - 1;  // the overflow group
            }
            w.group[i] = uint8_t(g);
            ++start[g + 1];
        }
        for (size_t g = 0; g < kGroups; ++g) start[g + 1] += start[g];
        for (size_t i = 0; i < n; ++i) w.order[start[w.group[i]]++] = uint32_t(i);
    }

    static constexpr int kMaxEvents = 1 << 22;  // as the one-path loop's guard

    struct Workspace final : BatchWorkspace {
        std::vector<std::unique_ptr<Sampler>> samplers;  // each lane's
        std::vector<PathState> paths;                    // each lane's
        std::vector<uint32_t> ids;                       // each lane's camera sample
        std::vector<int> events;                         // each lane's surface events so far
        // By position in the active list:
        std::vector<SurfaceHit> hits;
        std::vector<Ray> rays;
        std::vector<uint8_t> found, more, group;
        std::vector<uint32_t> order;
        // By shadow ray:
        std::vector<Ray> shadowRays;
        std::vector<uint32_t> shadowLane;
        std::vector<Color3> shadowValue;  // what the light sample adds if unblocked
        std::vector<uint8_t> blocked;
        std::vector<uint32_t> active, next, freeLanes;  // lanes
    };
};

}  // namespace musa
