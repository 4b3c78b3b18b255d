// The raw-throughput probe: how many incoherent rays per second Embree traces through a
// scene's geometry, with no shading, sampling or hit records, so a render's rays/s can be
// read as a fraction of what the BVH allows: closest-hit and any-hit (shadow) queries,
// one ray at a time as the renderer traces them, or in packets of 8, the bound on what
// tracing the same rays in packets could reach.
#pragma once
#include <cstdint>

namespace musa {

class Scene;

enum class RayQuery { Closest, Any };

struct RayProbeResult {
    uint64_t rays = 0;
    double seconds = 0;
    double hitFraction = 0;  ///< rays that hit something
    double raysPerSecond() const { return seconds > 0 ? double(rays) / seconds : 0; }
};

/// Traces `rays` random rays (origins uniform in the scene's bounding box, directions
/// uniform on the sphere; the same rays for every query and width) with `threads` workers
/// (0 = all).
RayProbeResult probeRayThroughput(const Scene &scene, uint64_t rays, int threads, RayQuery query = RayQuery::Closest,
                                  bool packets = false);

}  // namespace musa
