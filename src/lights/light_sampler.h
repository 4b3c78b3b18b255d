// Chooses the lights for next-event estimation: one light in proportion to estimated power
// (default) or uniformly, or every light at once ("all": one sample of each, pbrt-v3's
// "all" strategy, for scenes with a few lights of which different ones matter in different
// places). Its probabilities also enter the MIS weights of emission found by BSDF sampling;
// with "all" every light's probability is 1.
#pragma once
#include <unordered_map>
#include <vector>
#include "core/distribution.h"
#include "lights/light.h"

namespace musa {

class LightSampler {
public:
    enum class Mode { Power, Uniform, All };
    LightSampler() = default;
    LightSampler(const std::vector<LightPtr> &lights, Mode mode);
    /// A light and its probability; nullptr if there are no lights. (Not for Mode::All,
    /// whose callers take every light in lights().)
    const Light *sample(float u, float *pmf, float *uRemapped = nullptr) const;
    float pmf(const Light *l) const;
    bool empty() const { return lights_.empty(); }
    bool all() const { return mode_ == Mode::All; }
    const std::vector<const Light *> &lights() const { return lights_; }

private:
    Mode mode_ = Mode::Power;
    std::vector<const Light *> lights_;
    Distribution1D dist_;
    std::unordered_map<const Light *, size_t> index_;
};

}  // namespace musa
