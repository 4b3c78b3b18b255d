// The sampler types (samplers/registry.cpp): adding one is a line there.
#pragma once
#include "params/registry.h"

namespace musa {

class Sampler;
/// Every sampler is created with the scene's "samples" (1 when absent) and kDefaultSeed
/// (samplers/sampler.h); a render's settings may change both (render/render_settings.h).
const Registry<Sampler> &samplerRegistry();

}  // namespace musa
