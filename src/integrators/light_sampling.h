// Next-event estimation: a light sample from a scattering vertex (integrators/
// path_vertex.h), with its visibility (or, where shadows cross surfaces, its
// transmittance through the vertex's medium) and a weight the caller chooses:
// `weight(light, lightPdf, scatterPdf, delta)`, lightPdf including the light's pick and
// scatterPdf the density with which the vertex's own sampling draws the direction. The
// result is f * L * Tr * weight / lightPdf.
//
// Where shadows stop at the first surface, the shadow ray goes to a `shadow(ray, value)`
// callable the caller may pass, which returns what the sample adds now: ShadowNow traces
// the ray at once and returns value, or black if it is blocked (the one-path loop); the
// batched loop (integrators/batched_path.h) records the ray and value, returns black, and
// adds the value once its packet of shadow rays has been traced. Nothing is drawn after
// the shadow test, so deferring it leaves every path's random numbers as they were.
#pragma once
#include "lights/light_sampler.h"
#include "scene/scene.h"

namespace musa {

/// Traces a shadow ray at once.
struct ShadowNow {
    const Scene &scene;
    Color3 operator()(const Ray &ray, const Color3 &value) const { return scene.occluded(ray) ? Color3(0) : value; }
};

/// A sample of `light`, chosen with probability pmf, from random numbers (u, uc).
template <class Vertex, class Weight, class Shadow>
Color3 sampleOneLight(const Scene &scene, const Light *light, float pmf, Vec2f u, float uc, const Vertex &v,
                      Weight &weight, Shadow &&shadow) {
    if (!light || !(pmf > 0)) return Color3(0);
    LightSample ls;
    if (!light->sample(v.context(), u, uc, ls) || !(ls.pdf > 0) || ls.L.isBlack()) return Color3(0);
    float scatterPdf;
    Color3 f = v.value(ls.wi, scatterPdf);
    if (f.isBlack()) return Color3(0);
    Ray shadowRay = v.shadowRay(ls.wi, ls.dist, ls.p);
    const float lightPdf = pmf * ls.pdf;
    if (scene.shadowsCrossSurfaces()) {
        Color3 Tr = scene.transmittance(shadowRay, v.medium());
        if (Tr.isBlack()) return Color3(0);
        return f * ls.L * Tr * (weight(light, lightPdf, scatterPdf, ls.delta) / lightPdf);
    }
    return shadow(shadowRay, f * ls.L * (weight(light, lightPdf, scatterPdf, ls.delta) / lightPdf));
}
template <class Vertex, class Weight>
Color3 sampleOneLight(const Scene &scene, const Light *light, float pmf, Vec2f u, float uc, const Vertex &v,
                      Weight &weight) {
    return sampleOneLight(scene, light, pmf, u, uc, v, weight, ShadowNow{scene});
}

/// One light sample chosen by `lights` for the vertex; with the "all" light sampler, one
/// sample of every light, summed (each with its own shadow ray).
template <class Vertex, class Weight, class Shadow>
Color3 sampleLight(const Scene &scene, const LightSampler &lights, Sampler &sampler, const Vertex &v, Weight &&weight,
                   Shadow &&shadow) {
    if (lights.all()) {
        Color3 sum(0);
        for (const Light *l : lights.lights()) {
            Vec2f u = sampler.next2D();
            sum += sampleOneLight(scene, l, 1, u, sampler.next1D(), v, weight, shadow);
        }
        return sum;
    }
    float pick = sampler.next1D();
    Vec2f u = sampler.next2D();
    float uc = sampler.next1D();
    float pmf;
    const Light *light = lights.sample(pick, v.context(), &pmf);
    return sampleOneLight(scene, light, pmf, u, uc, v, weight, shadow);
}
template <class Vertex, class Weight>
Color3 sampleLight(const Scene &scene, const LightSampler &lights, Sampler &sampler, const Vertex &v, Weight &&weight) {
    return sampleLight(scene, lights, sampler, v, weight, ShadowNow{scene});
}

}  // namespace musa
