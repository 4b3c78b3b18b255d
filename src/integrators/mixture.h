// darts' path_tracer_mixture strategy (see integrators/path_strategies.h for what a
// strategy answers): each next direction is drawn from the mixture, half and half, of
// the vertex's own sampling (BSDF or phase function) and light sampling, and weighted by
// the mixture's density (one-sample MIS, balance heuristic); emission counts wherever the
// path finds it. The light half's density of a direction counts every light that could
// have drawn it, occluded or not: a ray through the emitters alone finds them. Delta
// lights, which no direction finds, get a light sample of their own, unweighted.
#pragma once
#include <memory>
#include "integrators/path_strategies.h"
#include "shapes/embree_scene.h"

namespace musa {

class MixtureStrategy : public StrategyBase {
public:
    static constexpr bool kIncompleteLightPdf = false;
    static constexpr bool kSamplesLights = true;
    /// The lights a direction can find (sampled by power or uniformly, or by the BVH; "all"
    /// is refused by the factory), the delta ones apart, and the emissive shapes alone in
    /// a BVH of their own.
    void prepare(const Scene &scene, LightSampler::Mode mode);

    template <class Vertex, class Shadow>
    Color3 direct(const Scene &scene, Sampler &sampler, const Vertex &v, Shadow &&shadow) const {
        Color3 sum(0);
        auto one = [](const Light *, float, float, bool) { return 1.0f; };
        for (const Light *l : deltaLights_) {
            Vec2f u = sampler.next2D();
            sum += sampleOneLight(scene, l, 1, u, sampler.next1D(), v, one, shadow);
        }
        return sum;
    }

    /// With probability 1/2 (1 at a purely specular vertex, or with no lights a direction
    /// can find) the vertex's own sample, else a light sample.
    template <class Vertex>
    bool scatter(const Scene &scene, Sampler &sampler, const Vertex &v, ScatterSample &s) const {
        const LightContext &at = v.context();
        float pScatter = v.deltaOnly() || lights_.empty() ? 1.0f : 0.5f;
        float pick = sampler.next1D();
        float scatterPdf = 0;
        Color3 f;
        if (pick < pScatter) {
            ScatterSample own;
            if (!v.sample(sampler, own)) return false;
            s.wi = own.wi;
            s.delta = own.delta;
            s.pdf = 0;
            if (own.delta) {  // only this half draws it: its weight over the chance of this half
                s.weight = own.weight / pScatter;
                return true;
            }
            f = v.value(s.wi, scatterPdf);
        } else {
            float pmf, uc = sampler.next1D();
            Vec2f u = sampler.next2D();
            const Light *light = lights_.sample(sampler.next1D(), at, &pmf);
            LightSample ls;
            if (!light || !light->sample(at, u, uc, ls) || !(ls.pdf > 0)) return false;
            s.wi = ls.wi;
            s.delta = false;
            s.pdf = 0;
            f = v.value(s.wi, scatterPdf);
        }
        if (f.isBlack()) return false;
        float pdf = pScatter * scatterPdf;
        if (pScatter < 1) pdf += (1 - pScatter) * lightDirectionPdf(scene, at, s.wi, v.probe(s.wi));
        if (!(pdf > 0)) return false;
        s.weight = f / pdf;
        return true;
    }
    bool weighsEmission(bool) const { return false; }
    float emissionWeight(bool, float, const LightContext &, const Light *, float) const { return 1; }

private:
    /// The density (solid angle) with which the light half draws direction wi from at.p:
    /// every light that could have drawn it, whatever lies between. `probe` is the ray
    /// from at.p along wi.
    float lightDirectionPdf(const Scene &scene, const LightContext &at, const Vec3f &wi, Ray probe) const;

    std::vector<const Light *> deltaLights_;  // the lights no direction finds
    std::shared_ptr<EmbreeScene> emitters_;    // the emissive shapes alone
};

}  // namespace musa
