// Next-event estimation: a light sample from a scattering vertex (integrators/
// path_vertex.h), with its visibility (or, where shadows cross surfaces, its
// transmittance through the vertex's medium) and a weight the caller chooses:
// `weight(light, lightPdf, scatterPdf, delta)`, lightPdf including the light's pick and
// scatterPdf the density with which the vertex's own sampling draws the direction. The
// result is f * L * Tr * weight / lightPdf.
#pragma once
#include "lights/light_sampler.h"
#include "scene/scene.h"

namespace musa {

/// A sample of `light`, chosen with probability pmf, from random numbers (u, uc).
template <class Vertex, class Weight>
Color3 sampleOneLight(const Scene &scene, const Light *light, float pmf, Vec2f u, float uc, const Vertex &v,
                      Weight &weight) {
    if (!light || !(pmf > 0)) return Color3(0);
    LightSample ls;
    if (!light->sample(v.context(), u, uc, ls) || !(ls.pdf > 0) || ls.L.isBlack()) return Color3(0);
    float scatterPdf;
    Color3 f = v.value(ls.wi, scatterPdf);
    if (f.isBlack()) return Color3(0);
    Ray shadow = v.shadowRay(ls.wi, ls.dist, ls.p);
    Color3 Tr(1);
    if (scene.shadowsCrossSurfaces()) {
        Tr = scene.transmittance(shadow, v.medium());
        if (Tr.isBlack()) return Color3(0);
    } else if (scene.occluded(shadow)) {
        return Color3(0);
    }
    float lightPdf = pmf * ls.pdf;
    return f * ls.L * Tr * (weight(light, lightPdf, scatterPdf, ls.delta) / lightPdf);
}

/// One light sample chosen by `lights` for the vertex; with the "all" light sampler, one
/// sample of every light, summed.
template <class Vertex, class Weight>
Color3 sampleLight(const Scene &scene, const LightSampler &lights, Sampler &sampler, const Vertex &v, Weight &&weight) {
    if (lights.all()) {
        Color3 sum(0);
        for (const Light *l : lights.lights()) {
            Vec2f u = sampler.next2D();
            sum += sampleOneLight(scene, l, 1, u, sampler.next1D(), v, weight);
        }
        return sum;
    }
    float pick = sampler.next1D();
    Vec2f u = sampler.next2D();
    float uc = sampler.next1D();
    float pmf;
    const Light *light = lights.sample(pick, v.context(), &pmf);
    return sampleOneLight(scene, light, pmf, u, uc, v, weight);
}

}  // namespace musa
