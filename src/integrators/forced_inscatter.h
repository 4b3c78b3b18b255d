// Forced in-scattering ("in_scatter": "forced", with the nee and mis strategies): direct
// light estimated once per homogeneous medium segment, whatever the free-flight sample
// does, for thin, sunlit haze where real scattering events are rare.
//   Technique A draws a point in proportion to transmittance and there takes a light
//   sample and, with phase sampling (mis), a phase sample, followed through medium
//   interfaces to the emitter it reaches (it finds the sky through a window that light
//   samples drawn toward the sun rarely do).
//   Technique B ("equiangular", on by default) picks a light that has a position, draws a
//   point equiangularly toward it (media/equiangular.h) and there samples that light:
//   haze close to a small bright light.
// Each sample is weighted by the heuristic over the joint densities of (distance,
// direction) of the techniques that could have drawn it.
#pragma once
#include "integrators/mis.h"
#include "lights/light_sampler.h"
#include "media/medium.h"
#include "scene/scene.h"

namespace musa {

class ForcedInScatter {
public:
    ForcedInScatter(bool phaseSampling, bool equiangular, MisHeuristic mis)
        : phaseSampling_(phaseSampling), equiangular_(equiangular), mis_(mis) {}
    /// The lights technique B draws toward: those of the scene with a position.
    void prepare(const Scene &scene, LightSampler::Mode mode);
    /// The direct light scattered toward ray.o over the segment [0, tMax) of `ray` in the
    /// homogeneous `medium`; `lights` are the strategy's, which technique A samples.
    Color3 estimate(const Scene &scene, const LightSampler &lights, Sampler &sampler, const Ray &ray, float tMax,
                    const Medium *medium) const;

private:
    bool phaseSampling_;
    bool equiangular_;
    MisHeuristic mis_;
    LightSampler positionalLights_;
};

}  // namespace musa
