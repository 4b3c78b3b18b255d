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

    /// Builds the BVH of `shapes`. `robust` asks for Embree's robust traversal, which
    /// lets no ray through an edge two triangles share (without it about one ray in two
    /// million did, on the Cornell box: bench/robust_leaks.sh); it costs some speed.
    void build(const std::vector<ShapePtr> &shapes, Layout layout = Layout::Auto, bool robust = true);
    /// Whether the last build used the compact layout, and how many primitives it holds.
    bool compact() const { return compact_; }
    size_t primitives() const { return primitives_; }
    /// Nearest hit in (ray.tmin, ray.tmax); fills `hit` (except material frame work).
    bool intersect(const Ray &ray, SurfaceHit &hit) const {
        ++rayCount;
        return intersectIn(scene_, byGeomId_, ray, hit, ~0u);
    }
    /// Distance to the nearest hit (infinity if none), and nothing else: Embree's raw
    /// traversal cost, for the throughput probe.
    float nearestHitDistance(const Ray &ray) const;
    /// Any hit in (ray.tmin, ray.tmax).
    bool occluded(const Ray &ray) const { return occludedBy(ray, ~0u); }

    // Rays through pass-through surfaces (medium boundaries, `transparent`): a shape with
    // any pass-through material is kept apart from the opaque ones, by its Embree mask in
    // the whole scene and in a small scene of its own, so that one query over the opaque
    // shapes settles what blocks the ray, and only the pass-through shapes are walked for
    // the media between them.

    /// Any hit on a shape without pass-through materials in (ray.tmin, ray.tmax).
    bool occludedByOpaque(const Ray &ray) const { return occludedBy(ray, kOpaqueMask); }
    /// Nearest hit on a shape with pass-through materials (false when there are none). Not
    /// counted in rayCount: the shadow ray was, by its any-hit query, and these walk a scene
    /// of a few shapes (counting them would flatter rays/s against the throughput probe).
    bool intersectPassThrough(const Ray &ray, SurfaceHit &hit) const {
        return passScene_ && intersectIn(passScene_, byPassGeomId_, ray, hit, ~0u);
    }
    /// Nearest hit on a shape without pass-through materials.
    bool intersectOpaque(const Ray &ray, SurfaceHit &hit) const {
        ++rayCount;
        return intersectIn(scene_, byGeomId_, ray, hit, kOpaqueMask);
    }
    /// Queries of n rays at once, traced in Embree's packets of packetWidth() rays: the
    /// nearest hit of each (found[k], and hits[k] as intersect() fills it), or whether
    /// each is blocked. `coherent` tells Embree the rays start close and run alike (camera
    /// rays). Counted in rayCount (and shadowRayCount) like single rays.
    void intersect(const Ray *rays, size_t n, SurfaceHit *hits, uint8_t *found, bool coherent) const;
    void occluded(const Ray *rays, size_t n, uint8_t *blocked) const;
    /// 16 where this machine's Embree traces 16 rays per instruction (AVX-512), else 8.
    int packetWidth() const { return packetWidth_; }

    /// The two raw queries for kPacket rays at once, through Embree's packet traversal
    /// (for the throughput probe: what a renderer tracing rays in packets could reach).
    static constexpr int kPacket = 8;
    void nearestHitDistances(const Ray *rays, float *t) const;
    void occluded(const Ray *rays, bool *blocked) const;

    /// Rays traced by the calling thread (all scenes), and how many of them were shadow
    /// (any-hit) rays, for statistics. Counted for every ray, so read and written in the
    /// initial-exec TLS model: in the Python extension (a shared object) the default model
    /// calls __tls_get_addr each time, which cost 4-9% of render time (bench/NOTES.md). The
    /// 16 bytes come from the static TLS glibc keeps for libraries loaded later.
    [[gnu::tls_model("initial-exec")]] inline static thread_local uint64_t rayCount = 0;
    [[gnu::tls_model("initial-exec")]] inline static thread_local uint64_t shadowRayCount = 0;

private:
    static constexpr unsigned kOpaqueMask = 1, kPassThroughMask = 2;
    bool intersectIn(RTCScene scene, const std::vector<const Shape *> &byGeomId, const Ray &ray, SurfaceHit &hit,
                     unsigned mask) const;
    bool occludedBy(const Ray &ray, unsigned mask) const;
    /// Fills `hit` from Embree's hit record of `ray`.
    void fill(const std::vector<const Shape *> &byGeomId, const Ray &ray, unsigned geomId, unsigned instId,
              unsigned primId, float u, float v, float t, SurfaceHit &hit) const;
    template <int W>
    void intersectPackets(const Ray *rays, size_t n, SurfaceHit *hits, uint8_t *found, bool coherent) const;
    template <int W>
    void occludedPackets(const Ray *rays, size_t n, uint8_t *blocked) const;

    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    RTCScene passScene_ = nullptr;  // the pass-through shapes alone, or none
    std::vector<const Shape *> byGeomId_, byPassGeomId_;
    bool compact_ = false;
    size_t primitives_ = 0;
    int packetWidth_ = 8;
};

}  // namespace musa
