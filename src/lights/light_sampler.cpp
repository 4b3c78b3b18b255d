#include "lights/light_sampler.h"
#include <cmath>

namespace musa {

LightSampler::LightSampler(const std::vector<LightPtr> &lights, Mode mode) : mode_(mode) {
    std::vector<float> w;
    for (const auto &l : lights) {
        float p = mode == Mode::Power ? l->power() : 1.0f;
        if (!std::isfinite(p) || p < 0) p = 0;
        index_[l.get()] = lights_.size();
        lights_.push_back(l.get());
        w.push_back(p);
    }
    // A light whose power is unknown (zero estimate) keeps a small share, so nothing
    // that emits is ever impossible to sample.
    float total = 0;
    for (float x : w) total += x;
    for (float &x : w) x = total > 0 ? std::max(x, 1e-3f * total / float(w.size())) : 1.0f;
    if (!w.empty()) dist_ = Distribution1D(w);
}

const Light *LightSampler::sample(float u, float *pmf, float *uRemapped) const {
    if (lights_.empty()) return nullptr;
    size_t i = dist_.sampleDiscrete(u, pmf, uRemapped);
    return lights_[i];
}

float LightSampler::pmf(const Light *l) const {
    auto it = index_.find(l);
    if (it == index_.end()) return 0;
    return mode_ == Mode::All ? 1.0f : dist_.pmf(it->second);
}

}  // namespace musa
