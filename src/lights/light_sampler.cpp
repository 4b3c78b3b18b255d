#include "lights/light_sampler.h"
#include <cmath>

namespace musa {

LightSampler::LightSampler(const std::vector<LightPtr> &lights, Mode mode) : mode_(mode) {
    std::vector<float> w;
    std::vector<LightBVH::Item> items;
    for (const auto &l : lights) {
        lights_.push_back(l.get());
        float p = mode == Mode::Uniform ? 1.0f : l->power();
        if (!std::isfinite(p) || p < 0) p = 0;
        LightBounds b;
        if (mode == Mode::Bvh && l->bounds(b)) {
            items.push_back({p, b.box, b.normals, b.twoSided, b.cosEmission});
            bvhLights_.push_back(l.get());
            continue;
        }
        index_[l.get()] = {entries_.size(), -1};
        entries_.push_back(l.get());
        w.push_back(mode == Mode::Bvh ? 1.0f : p);
    }
    if (!items.empty()) {
        // (pbrt-v4's split: each light without bounds and the tree get equal shares, so a
        // sun whose power dwarfs a lamp's does not starve the lamp where it matters)
        bvh_ = LightBVH(items);
        for (size_t i = 0; i < bvhLights_.size(); ++i) index_[bvhLights_[i]] = {entries_.size(), int(i)};
        entries_.push_back(nullptr);
        w.push_back(1.0f);
    }
    // A light whose power is unknown (zero estimate) keeps a small share, so nothing
    // that emits is ever impossible to sample.
    float total = 0;
    for (float x : w) total += x;
    for (float &x : w) x = total > 0 ? std::max(x, 1e-3f * total / float(w.size())) : 1.0f;
    if (!w.empty()) dist_ = Distribution1D(w);
}

const Light *LightSampler::sample(float u, const LightContext &at, float *pmf, float *uRemapped) const {
    if (lights_.empty()) return nullptr;
    float p, v;
    size_t i = dist_.sampleDiscrete(u, &p, &v);
    if (entries_[i]) {
        if (pmf) *pmf = p;
        if (uRemapped) *uRemapped = v;
        return entries_[i];
    }
    float q;
    int item = bvh_.sample(at, v, &q, uRemapped);
    if (pmf) *pmf = p * q;
    return bvhLights_[size_t(item)];
}

float LightSampler::pmf(const Light *l, const LightContext &at) const {
    auto it = index_.find(l);
    if (it == index_.end()) return 0;
    if (mode_ == Mode::All) return 1.0f;
    float p = dist_.pmf(it->second.entry);
    return it->second.item < 0 ? p : p * bvh_.pmf(at, it->second.item);
}

}  // namespace musa
