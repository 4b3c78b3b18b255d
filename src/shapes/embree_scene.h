// The render-only acceleration structure: one Embree device and scene over all shapes.
#pragma once
#include <embree3/rtcore.h>
#include <vector>
#include "shapes/shape.h"

namespace musa {

class EmbreeScene {
public:
    EmbreeScene();
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene &) = delete;
    EmbreeScene &operator=(const EmbreeScene &) = delete;

    /// How the BVH is stored: Embree's compact layout (triangles by index, about half the
    /// memory, about 20% slower traversal), or its fast one; Auto is compact above
    /// kCompactAbove triangles, where memory starts to matter more than speed.
    enum class Layout { Auto, Fast, Compact };
    static constexpr size_t kCompactAbove = 1000000;

    void build(const std::vector<ShapePtr> &shapes, Layout layout = Layout::Auto);
    /// Whether the last build used the compact layout, and how many primitives it holds.
    bool compact() const { return compact_; }
    size_t primitives() const { return primitives_; }
    /// Nearest hit in (ray.tmin, ray.tmax); fills `hit` (except material frame work).
    bool intersect(const Ray &ray, SurfaceHit &hit) const;
    /// Distance to the nearest hit (infinity if none), and nothing else: Embree's raw
    /// traversal cost, for the throughput probe.
    float nearestHitDistance(const Ray &ray) const;
    /// Any hit in (ray.tmin, ray.tmax).
    bool occluded(const Ray &ray) const;
    /// The same two queries for kPacket rays at once, through Embree's packet traversal
    /// (for the throughput probe: what a renderer tracing rays in packets could reach).
    static constexpr int kPacket = 8;
    void nearestHitDistances(const Ray *rays, float *t) const;
    void occluded(const Ray *rays, bool *blocked) const;

    /// Rays traced by the calling thread (all scenes), and how many of them were shadow
    /// (any-hit) rays, for statistics.
    inline static thread_local uint64_t rayCount = 0;
    inline static thread_local uint64_t shadowRayCount = 0;

private:
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::vector<const Shape *> byGeomId_;
    bool compact_ = false;
    size_t primitives_ = 0;
};

}  // namespace musa
