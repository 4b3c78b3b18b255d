// Chooses the lights for next-event estimation: one light in proportion to estimated power
// (default) or uniformly, or in proportion to what it brings to the point ("bvh": lights
// with bounds in a LightBVH, chosen by power over squared distance and orientation; the
// tree as a whole and each light without bounds get equal shares, as in pbrt-v4), or
// every light at once ("all": one
// sample of each, pbrt-v3's "all" strategy, for scenes with a few lights of which
// different ones matter in different places). Its probabilities also enter the MIS weights
// of emission found by BSDF sampling; with "all" every light's probability is 1.
#pragma once
#include <unordered_map>
#include <vector>
#include "core/distribution.h"
#include "lights/light_bvh.h"
#include "lights/light.h"

namespace musa {

class LightSampler {
public:
    enum class Mode { Power, Uniform, All, Bvh };
    LightSampler() = default;
    LightSampler(const std::vector<LightPtr> &lights, Mode mode);
    /// A light chosen for `at` and its probability; nullptr if there are no lights. (Not
    /// for Mode::All, whose callers take every light in lights().) Only Mode::Bvh's choice
    /// depends on `at`.
    const Light *sample(float u, const LightContext &at, float *pmf, float *uRemapped = nullptr) const;
    /// The probability with which sample(..., at, ...) chooses l.
    float pmf(const Light *l, const LightContext &at) const;
    bool empty() const { return lights_.empty(); }
    bool all() const { return mode_ == Mode::All; }
    const std::vector<const Light *> &lights() const { return lights_; }

private:
    Mode mode_ = Mode::Power;
    std::vector<const Light *> lights_;
    // The choice among entries: one per light, or (Bvh) one per light without bounds and
    // a last one for the BVH of those with bounds.
    Distribution1D dist_;
    std::vector<const Light *> entries_;  // per entry of dist_: its light (nullptr: the BVH)
    LightBVH bvh_;
    std::vector<const Light *> bvhLights_;  // the BVH's items
    struct Place {
        size_t entry;  // in dist_
        int item;      // in the BVH, or -1
    };
    std::unordered_map<const Light *, Place> index_;
};

}  // namespace musa
