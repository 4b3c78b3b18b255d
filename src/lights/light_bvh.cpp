#include "lights/light_bvh.h"
#include <algorithm>
#include <cmath>
#include <numeric>

namespace musa {

LightBVH::LightBVH(const std::vector<Item> &in) {
    if (in.empty()) return;
    std::vector<Item> items = in;
    double total = 0;
    for (const Item &it : items)
        if (std::isfinite(it.power) && it.power > 0) total += it.power;
    float floor = total > 0 ? float(1e-3 * total / double(items.size())) : 1.0f;
    power_ = 0;
    for (Item &it : items) {
        if (!(std::isfinite(it.power) && it.power > floor)) it.power = floor;
        power_ += it.power;
    }
    trails_.assign(items.size(), 0);
    depths_.assign(items.size(), 0);
    nodes_.reserve(2 * items.size() - 1);
    std::vector<int> order(items.size());
    std::iota(order.begin(), order.end(), 0);
    build(order, 0, order.size(), items, 0, 0);
}

int LightBVH::build(std::vector<int> &order, size_t begin, size_t end, const std::vector<Item> &items, uint64_t trail,
                    int depth) {
    Bounds3 box, centres;
    float power = 0;
    DirectionCone normals;
    bool twoSided = false;
    float cosEmission = 1;
    for (size_t k = begin; k < end; ++k) {
        const Item &it = items[size_t(order[k])];
        box.expand(it.box);
        centres.expand(it.box.centre());
        power += it.power;
        normals = DirectionCone::unite(normals, it.normals);
        twoSided = twoSided || it.twoSided;
        cosEmission = std::min(cosEmission, it.cosEmission);
    }
    if (normals.empty()) normals = DirectionCone::all();
    int index = int(nodes_.size());
    Vec3f half = (box.hi - box.lo) * 0.5f;
    float cosN = std::clamp(normals.cosTheta, -1.0f, 1.0f);
    nodes_.push_back({box.centre(), lengthSquared(half), power, normals.w, cosN, std::sqrt(std::max(0.0f, 1 - cosN * cosN)),
                      cosEmission, twoSided, -1, -1});
    if (end - begin == 1) {
        int i = order[begin];
        nodes_[size_t(index)].item = i;
        trails_[size_t(i)] = trail;
        depths_[size_t(i)] = uint8_t(depth);
        return index;
    }
    // Split at the median of the centres along the axis where they spread most: a balanced
    // tree, so a path is at most log2(n) + 1 turns (its trail fits 64 bits).
    Vec3f extent = centres.hi - centres.lo;
    int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    size_t mid = begin + (end - begin) / 2;
    std::nth_element(order.begin() + long(begin), order.begin() + long(mid), order.begin() + long(end), [&](int a, int b) {
        float ca = items[size_t(a)].box.centre()[axis], cb = items[size_t(b)].box.centre()[axis];
        return ca < cb || (ca == cb && a < b);
    });
    build(order, begin, mid, items, trail, depth + 1);
    int right = build(order, mid, end, items, trail | (uint64_t(1) << depth), depth + 1);
    nodes_[size_t(index)].right = right;
    return index;
}

namespace {
/// cos(max(0, a - b)) from the angles' cosines and sines.
float cosOfDifferenceClamped(float cosA, float sinA, float cosB, float sinB) {
    return cosA >= cosB ? 1.0f : cosA * cosB + sinA * sinB;
}
}  // namespace

float LightBVH::importance(const Node &n, const LightContext &at) {
    Vec3f d = at.p - n.centre;
    float len2 = lengthSquared(d);
    // (at least a tiny distance, so that a point light's own position gives a finite value)
    float d2 = std::max({len2, n.radius2, 1e-12f});
    float invLen = len2 > 0 ? 1 / std::sqrt(len2) : 0.0f;
    // The angle the bounds subtend from p (every direction from a point inside them).
    float cosB = -1, sinB = 0;
    if (len2 > n.radius2) {
        float sin2B = n.radius2 / len2;
        cosB = std::sqrt(std::max(0.0f, 1 - sin2B));
        sinB = std::sqrt(sin2B);
    }
    // The receiver: the least angle between its normal (or the opposite) and a direction
    // to the bounds. (pbrt-v4's factor: either side, so that transmission counts.)
    float receiver = 1;
    if (at.n.x != 0 || at.n.y != 0 || at.n.z != 0) {
        float cosI = len2 > 0 ? std::abs(dot(at.n, d)) * invLen : 1.0f;
        float sinI = std::sqrt(std::max(0.0f, 1 - cosI * cosI));
        receiver = cosOfDifferenceClamped(cosI, sinI, cosB, sinB);
    }
    if (n.cosNormals <= -1) return n.power * receiver / d2;
    // The least angle between a direction from the bounds to p and a normal of the cone:
    // the angle from the axis to p's direction, less the cone's, less the angle the bounds
    // subtend.
    float cosW = len2 > 0 ? dot(n.axis, d) * invLen : 1.0f;
    if (n.twoSided) cosW = std::abs(cosW);
    float sinW = std::sqrt(std::max(0.0f, 1 - cosW * cosW));
    float cosX = cosOfDifferenceClamped(cosW, sinW, n.cosNormals, n.sinNormals);
    float sinX = std::sqrt(std::max(0.0f, 1 - cosX * cosX));
    float cosP = cosOfDifferenceClamped(cosX, sinX, cosB, sinB);
    // Emission reaches 90 degrees from a normal (a diffuse emitter; weighted by the cosine),
    // or none beyond the cone (a spot: cosEmission 1).
    return cosP > 0 && cosP >= n.cosEmission ? n.power * cosP * receiver / d2 : 0.0f;
}

float LightBVH::firstChildProbability(const Node &n, const LightContext &at) const {
    const Node &a = (&n)[1], &b = nodes_[size_t(n.right)];
    float ia = importance(a, at), ib = importance(b, at);
    float pa = ia / (ia + ib);
    if (!(pa >= 0 && pa <= 1)) pa = a.power / (a.power + b.power);  // (both underflowed or overflowed)
    // Neither child below kMinChild: a light's probability is then never 0 where its
    // importance rounds away (with path_tracer_nee, emission found by BSDF samples counts
    // only for lights that could not be sampled, so a light never drawn would be lost).
    return std::clamp(pa, kMinChild, 1 - kMinChild);
}

int LightBVH::sample(const LightContext &at, float u, float *pmf, float *uRemapped) const {
    if (nodes_.empty()) {
        if (pmf) *pmf = 0;
        return -1;
    }
    size_t n = 0;
    float prob = 1;
    while (nodes_[n].right >= 0) {
        float pa = firstChildProbability(nodes_[n], at);
        if (u < pa) {
            u = std::min(u / pa, 0x1.fffffep-1f);
            prob *= pa;
            n = n + 1;
        } else {
            float pb = 1 - pa;
            u = std::min((u - pa) / pb, 0x1.fffffep-1f);
            prob *= pb;
            n = size_t(nodes_[n].right);
        }
    }
    if (pmf) *pmf = prob;
    if (uRemapped) *uRemapped = u;
    return nodes_[n].item;
}

float LightBVH::pmf(const LightContext &at, int i) const {
    if (i < 0 || size_t(i) >= trails_.size()) return 0;
    size_t n = 0;
    float prob = 1;
    for (int k = 0; k < depths_[size_t(i)]; ++k) {
        float pa = firstChildProbability(nodes_[n], at);
        if (trails_[size_t(i)] >> k & 1) {
            prob *= 1 - pa;
            n = size_t(nodes_[n].right);
        } else {
            prob *= pa;
            n = n + 1;
        }
    }
    return prob;
}

}  // namespace musa
