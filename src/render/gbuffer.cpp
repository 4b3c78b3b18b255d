#include "render/gbuffer.h"
#include <algorithm>
#include "core/interaction.h"
#include "materials/material.h"
#include "media/medium.h"
#include "render/film.h"
#include "render/renderer.h"
#include <tuple>
#include "cameras/camera.h"
#include "samplers/sampler.h"
#include "scene/scene.h"

namespace musa {

namespace {

constexpr int kAlbedoSamples = 4;  // BSDF samples per camera sample (2x2 stratified)
constexpr int kMaxSteps = 16;      // mirrors, glass and medium boundaries followed

struct Feature {
    Color3 albedo{1};
    Vec3f normal{0, 0, 0};
    float depth = 0;  ///< to the first surface the camera ray hits
};

/// Through a medium, the feature is a mix: the medium's single-scattering albedo with
/// weight 1 - transmittance (the light it scatters toward the camera is shaded by it)
/// and the surface's behind it, with weight transmittance. The normal fades likewise.
Feature firstSurface(const Scene &scene, Sampler &sampler, Ray ray) {
    Feature f;
    f.albedo = Color3(0);
    Color3 tint(1);   // what reaches the camera of the next thing seen
    float clear = 1;  // the part of that not hidden by media (scales the normal)
    const Medium *medium = scene.cameraMedium;
    auto crossMedium = [&](float distance) {
        if (!medium) return;
        Color3 tr = medium->transmittance(ray.o, normalize(ray.d), distance), st = medium->sigmaT(), ss = medium->sigmaS();
        Color3 albedo(st.r > 0 ? ss.r / st.r : 0, st.g > 0 ? ss.g / st.g : 0, st.b > 0 ? ss.b / st.b : 0);
        f.albedo += tint * (Color3(1) - tr) * albedo;
        tint *= tr;
        clear *= tr.average();
    };
    for (int step = 0; step < kMaxSteps; ++step) {
        SurfaceHit h;
        if (!scene.intersect(ray, h)) {
            crossMedium(INFINITY);
            f.albedo += tint;
            return f;
        }
        crossMedium(length(h.p - ray.o));
        if (step == 0) f.depth = length(h.p - ray.o);
        const Material *m = h.material;
        if (!m || m->isInterface()) {
            if (m) tint *= m->transparency(h);
            medium = scene.mediumAfter(h, ray.d, medium);
            ray = continueRay(h, ray.d);
            continue;
        }
        faceViewer(*m, h);
        Vec3f wo = h.shading.toLocal(h.toViewer);
        if (m->isEmissive()) {
            f.albedo += tint;
            f.normal = h.shading.n * clear;
            return f;
        }
        if (m->isDeltaOnly()) {
            BSDFSample bs;
            const float uc = sampler.next1D();  // (drawn first, as before: not left to the compiler)
            const Vec2f u = sampler.next2D();
            if (!m->sample(h, wo, u, uc, bs)) return f;
            tint *= bs.weight;
            Vec3f wi = h.shading.toWorld(bs.wi);
            medium = scene.mediumAfter(h, wi, medium);
            ray = spawnRay(h, wi);
            continue;
        }
        Color3 a(0);
        Vec2f jitter = sampler.next2D();
        float uc = sampler.next1D();
        for (int k = 0; k < kAlbedoSamples; ++k) {
            Vec2f u((float(k % 2) + jitter.x) * 0.5f, (float(k / 2) + jitter.y) * 0.5f);
            BSDFSample bs;
            float c = uc + float(k) / kAlbedoSamples;
            if (m->sample(h, wo, u, c - float(int(c)), bs) && bs.weight.isFinite()) a += bs.weight;
        }
        f.albedo += tint * a / float(kAlbedoSamples);
        f.normal = h.shading.n * clear;
        return f;
    }
    return f;  // lost between mirrors
}

}  // namespace

GBuffer renderGBuffer(const Scene &scene, int x0, int y0, int width, int height, int spp, int threads) {
    RenderSettings s;
    s.threads = threads;
    return renderGBuffer(scene, s, x0, y0, width, height, spp);
}

GBuffer renderGBuffer(const Scene &scene, const RenderSettings &settings, int x0, int y0, int width, int height,
                      int spp) {
    GBuffer g;
    g.albedo = g.albedoVar = g.normal = g.normalVar = g.depth = Image(width, height);
    if (width <= 0 || height <= 0 || spp < 1) return g;
    // The renderer's own pass and tile loop, with three films: albedo, normal and depth.
    Film albedo(x0, y0, width, height), normal(x0, y0, width, height), depth(x0, y0, width, height);
    renderAuxiliary(scene, settings, spp, {&albedo, &normal, &depth}, [&](Sampler &sampler, const Ray &ray, Color3 *out) {
        Feature f = firstSurface(scene, sampler, ray);
        out[0] = f.albedo;
        out[1] = Color3(f.normal.x, f.normal.y, f.normal.z);
        out[2] = Color3(f.depth);
    });
    for (size_t i = 0; i < albedo.pixelCount(); ++i) {
        for (auto [film, mean, var] : {std::tuple{&albedo, &g.albedo, &g.albedoVar}, {&normal, &g.normal, &g.normalVar}}) {
            PixelSamples p = film->pixel(i);
            mean->pixels()[i] = p.sum / float(p.count);
            var->pixels()[i] = varianceOfMean(p.sum, p.sumSq, p.count);
        }
        PixelSamples d = depth.pixel(i);
        g.depth.pixels()[i] = d.sum / float(d.count);
    }
    return g;
}

}  // namespace musa
