// A bounding volume hierarchy over the lights that have bounds (emissive shapes, point and
// spot lights), for choosing one in proportion to an estimate of what it brings to a point
// (pbrt-v4's BVH light sampler): its power, over the squared distance from the point to its
// bounds' centre (clamped below by the bounds' radius), times the cosine of the smallest
// angle between a direction to the point and the cone of its surface normals, 0 beyond 90
// degrees (a one-sided emitter facing away), or 0 outside the cone for a spot light; and,
// for a point on a surface, times the cosine of the smallest angle between the surface's
// normal (either side) and a direction to the bounds. A scene with many
// lights then spends its light samples on the ones that light each point. Every light keeps
// a probability of at least kMinChild at each level of the tree, so none that emits is
// impossible to draw and the estimate stays unbiased with any mix of lights.
//
// A draw descends from the root, taking each child with probability in proportion to its
// importance at the point and reusing the uniform; the probability of a light at a point
// is the product along its path, which pmf() retraces from the turns recorded for it, with
// the same arithmetic, so it is exactly the probability the draw had.
#pragma once
#include <cstdint>
#include <vector>
#include "core/bounds.h"
#include "core/direction_cone.h"
#include "core/vector.h"
#include "core/light_context.h"

namespace musa {

class LightBVH {
public:
    /// A light's power estimate and its world-space bounds (a single point for a point light).
    struct Item {
        float power;
        Bounds3 box;
        DirectionCone normals = DirectionCone::all();  // it emits within 90 degrees of these
        bool twoSided = false;                          // and of their opposites
        float cosEmission = 0;                          // (1: only within the cone, a spot)
    };
    LightBVH() = default;
    /// Items whose power is below 1e-3 of the mean, or not finite, count with that much,
    /// so that nothing that emits is impossible to draw.
    explicit LightBVH(const std::vector<Item> &items);

    bool empty() const { return nodes_.empty(); }
    size_t size() const { return trails_.size(); }
    /// Total power of the items (after the floor above).
    double power() const { return power_; }
    /// The item drawn for `at` from u in [0, 1), its probability, and u remapped to [0, 1)
    /// for reuse; -1 if empty.
    int sample(const LightContext &at, float u, float *pmf, float *uRemapped = nullptr) const;
    /// The probability with which sample(at, ...) draws item i.
    float pmf(const LightContext &at, int i) const;

    /// The least probability of either child at a node: (1e-3)^depth stays a normal float
    /// to depth 12 (4096 lights), beyond which a light's probability can round to 0 where
    /// others outweigh it by 1e3 at every level.
    static constexpr float kMinChild = 1e-3f;

private:
    struct Node {
        Vec3f centre;
        float radius2;  // squared half diagonal of the bounds
        float power;
        Vec3f axis;     // the cone of the normals below
        float cosNormals, sinNormals;
        float cosEmission;  // the widest spread of emission about a normal below
        bool twoSided;
        int32_t right;  // interior: index of the second child (the first follows the node); leaf: -1
        int32_t item;   // leaf: the item
    };
    /// The probability of taking the first child of interior node n for `at`.
    float firstChildProbability(const Node &n, const LightContext &at) const;
    static float importance(const Node &n, const LightContext &at);
    int build(std::vector<int> &order, size_t begin, size_t end, const std::vector<Item> &items, uint64_t trail,
              int depth);

    std::vector<Node> nodes_;
    std::vector<uint64_t> trails_;  // per item: bit k set where its path takes the second child at depth k
    std::vector<uint8_t> depths_;   // per item: the depth of its leaf
    double power_ = 0;
};

}  // namespace musa
