#include "tools/raybench.h"
#include <stdexcept>
#include "loader/loader.h"
#include "render/progress.h"
#include "render/ray_probe.h"

namespace musa {

int runRayBench(const RayBenchOptions &opts, std::FILE *out) {
    try {
        LoadOptions lo;
        lo.printWarnings = false;
        lo.allowUnknownKeys = opts.allowUnknownKeys;
        auto scene = loadScene(opts.scenePath, lo);
        struct Mode {
            const char *name;
            RayQuery query;
            bool packets;
        };
        const Mode modes[] = {{"closest hit, one ray at a time", RayQuery::Closest, false},
                              {"any hit (shadow rays), one at a time", RayQuery::Any, false},
                              {"closest hit, packets of 8", RayQuery::Closest, true},
                              {"any hit, packets of 8", RayQuery::Any, true}};
        for (const Mode &m : modes) {
            RayProbeResult r = probeRayThroughput(*scene, opts.rays, opts.threads, m.query, m.packets);
            if (r.rays == 0) throw std::runtime_error(opts.scenePath + ": the scene has no bounded geometry to probe");
            if (&m == modes)
                std::fprintf(out, "raw Embree throughput, %llu random rays, %.0f%% hit:\n", (unsigned long long)r.rays,
                             100 * r.hitFraction);
            std::fprintf(out, "  %-38s %s rays/s (%.2f s)\n", m.name, formatCount(r.raysPerSecond()).c_str(), r.seconds);
        }
        return 0;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}

}  // namespace musa
