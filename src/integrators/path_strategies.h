// How a path tracer finds light. The bounce loop (integrators/path.cpp) is one; at every
// scattering vertex, on a surface or in a medium (integrators/path_vertex.h), it asks
// its strategy three things:
//   direct(scene, sampler, vertex, shadow)
//                                         the light samples taken there (if kSamplesLights
//                                         and the vertex is not purely specular), their
//                                         shadow rays tested by `shadow` (light_sampling.h);
//   scatter(scene, sampler, vertex, s)    the next direction, its throughput weight, and
//                                         the density (s.pdf) with which emission found
//                                         along it is weighed; false ends the path;
//   emissionWeight(specular, prevPdf, from, light, lightPdf)
//                                         the weight of emission that direction finds
//                                         (lightPdf, the light's density of the direction
//                                         from `from`, is computed only if weighsEmission).
// and once per render, prepare(scene, mode) builds its light tables. kIncompleteLightPdf
// says whether lights may leave to the scattering sample the directions they light only
// dimly (LightContext::allowIncompletePdf); kSamplesLights whether it takes light samples
// (and so sees point and directional lights at all). The strategies:
//   mats - BSDF sampling only; emission counts where a path happens to hit it.
//   nee  - a light sample (next-event estimation) at every non-specular vertex; emission
//          found by the BSDF sample counts only after a specular bounce.
//   mis  - both, weighted by the power heuristic (Veach 1995).
//   mixture (integrators/mixture.h) - one direction from the mixture of the two.
#pragma once
#include "integrators/light_sampling.h"
#include "integrators/mis.h"
#include "integrators/path_vertex.h"

namespace musa {

/// What every strategy has: the lights its light samples choose among.
class StrategyBase {
public:
    const LightSampler &lights() const { return lights_; }

protected:
    LightSampler lights_;
};

class MatsStrategy : public StrategyBase {
public:
    static constexpr bool kIncompleteLightPdf = false;
    static constexpr bool kSamplesLights = false;
    void prepare(const Scene &scene, LightSampler::Mode mode) { lights_ = LightSampler(scene.lights, mode); }
    template <class Vertex, class Shadow>
    Color3 direct(const Scene &, Sampler &, const Vertex &, Shadow &&) const { return Color3(0); }
    template <class Vertex>
    bool scatter(const Scene &, Sampler &sampler, const Vertex &v, ScatterSample &s) const { return v.sample(sampler, s); }
    bool weighsEmission(bool) const { return false; }
    float emissionWeight(bool, float, const LightContext &, const Light *, float) const { return 1; }
};

class NeeStrategy : public StrategyBase {
public:
    static constexpr bool kIncompleteLightPdf = false;
    static constexpr bool kSamplesLights = true;
    void prepare(const Scene &scene, LightSampler::Mode mode) { lights_ = LightSampler(scene.lights, mode); }
    template <class Vertex, class Shadow>
    Color3 direct(const Scene &scene, Sampler &sampler, const Vertex &v, Shadow &&shadow) const {
        return sampleLight(
            scene, lights_, sampler, v, [](const Light *, float, float, bool) { return 1.0f; }, shadow);
    }
    template <class Vertex>
    bool scatter(const Scene &, Sampler &sampler, const Vertex &v, ScatterSample &s) const { return v.sample(sampler, s); }
    bool weighsEmission(bool) const { return false; }
    /// Lights were sampled (after a non-specular bounce); emitters no light samples can't be.
    float emissionWeight(bool specular, float, const LightContext &, const Light *light, float) const {
        return specular || !light ? 1.0f : 0.0f;
    }
};

class MisStrategy : public StrategyBase {
public:
    static constexpr bool kIncompleteLightPdf = true;
    static constexpr bool kSamplesLights = true;
    explicit MisStrategy(MisHeuristic mis) : mis_(mis) {}
    /// Every light sample has a BSDF or phase sample beside it, which finds a uniform
    /// background at least as well: such lights are left to it (their emission then has
    /// weight 1), and light samples go to the others.
    void prepare(const Scene &scene, LightSampler::Mode mode) {
        std::vector<LightPtr> sampled;
        for (const LightPtr &l : scene.lights)
            if (!l->foundAsWellByScattering()) sampled.push_back(l);
        lights_ = LightSampler(sampled, mode);
    }
    template <class Vertex, class Shadow>
    Color3 direct(const Scene &scene, Sampler &sampler, const Vertex &v, Shadow &&shadow) const {
        return sampleLight(
            scene, lights_, sampler, v,
            [&](const Light *, float lightPdf, float scatterPdf, bool delta) {
                return delta ? 1.0f : mis_(lightPdf, scatterPdf);
            },
            shadow);
    }
    template <class Vertex>
    bool scatter(const Scene &, Sampler &sampler, const Vertex &v, ScatterSample &s) const { return v.sample(sampler, s); }
    bool weighsEmission(bool specular) const { return !specular; }
    float emissionWeight(bool specular, float prevPdf, const LightContext &from, const Light *light, float lightPdf) const {
        if (specular || !light) return 1;
        return mis_(prevPdf, lights_.pmf(light, from) * lightPdf);
    }

private:
    MisHeuristic mis_;
};

}  // namespace musa
