// Chooses one light for next-event estimation: in proportion to estimated power
// (default) or uniformly. Its probabilities also enter the MIS weights of emission
// found by BSDF sampling.
#pragma once
#include <unordered_map>
#include <vector>
#include "core/distribution.h"
#include "lights/light.h"

namespace musa {

class LightSampler {
public:
    LightSampler() = default;
    LightSampler(const std::vector<LightPtr> &lights, bool uniform);
    /// A light and its probability; nullptr if there are no lights.
    const Light *sample(float u, float *pmf, float *uRemapped = nullptr) const;
    float pmf(const Light *l) const;
    bool empty() const { return lights_.empty(); }

private:
    std::vector<const Light *> lights_;
    Distribution1D dist_;
    std::unordered_map<const Light *, size_t> index_;
};

}  // namespace musa
