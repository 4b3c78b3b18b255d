#include "integrators/forced_inscatter.h"
#include "integrators/light_sampling.h"
#include "integrators/path_vertex.h"
#include "media/equiangular.h"

namespace musa {

namespace {

/// Emission a phase-sampled direction wi from at.p reaches, through medium interfaces,
/// times transmittance; `weight(light, pdf)` gives its MIS weight from the light and the
/// light's solid-angle density of wi.
template <class Weight>
Color3 phaseEmission(const Scene &scene, const LightContext &at, const Vec3f &wi, const Medium *medium, Weight weight) {
    SurfaceHit h;
    Color3 Tr, Ld(0);
    Ray r(at.p, wi);
    if (!scene.intersectThroughInterfaces(r, medium, h, Tr)) {
        if (Tr.isBlack()) return Ld;
        for (const Light *l : scene.infiniteLights()) {
            float lightPdf;
            Color3 Le = l->LeAndPdf(wi, at, &lightPdf);
            if (!Le.isBlack()) Ld += Tr * Le * weight(l, lightPdf);
        }
        return Ld;
    }
    const Material &m = *h.material;
    if (Tr.isBlack() || !m.isEmissive()) return Ld;
    faceViewer(m, h);
    Color3 Le = m.emitted(h, h.shading.toLocal(h.toViewer));
    const Light *light = scene.areaLight(h.shape);
    if (!Le.isBlack() && light) Ld += Tr * Le * weight(light, light->pdf(at, wi, &h));
    return Ld;
}

}  // namespace

void ForcedInScatter::prepare(const Scene &scene, LightSampler::Mode mode) {
    std::vector<LightPtr> positional;
    Vec3f c;
    for (const LightPtr &l : scene.lights)
        if (l->position(c)) positional.push_back(l);
    // (technique B picks a light for a whole segment, not for a point: no BVH)
    positionalLights_ = LightSampler(positional, mode == LightSampler::Mode::Bvh ? LightSampler::Mode::Power : mode);
}

Color3 ForcedInScatter::estimate(const Scene &scene, const LightSampler &lights, Sampler &sampler, const Ray &ray,
                                 float tMax, const Medium *medium) const {
    const Vec3f wo = -ray.d;
    // Density with which technique B draws the point at distance t for light l, with its
    // pick of l (0 for lights B does not sample).
    auto pdfB = [&](const Light *l, float t) {
        Vec3f c;
        float pmf = equiangular_ ? positionalLights_.pmf(l, ray.o) : 0;
        if (!(pmf > 0) || !l->position(c)) return 0.0f;
        return pmf * Equiangular(ray.o, ray.d, c, tMax).pdf(t);
    };
    Color3 L(0);

    // Technique A.
    float uc = sampler.next1D(), ud = sampler.next1D();
    float t, pdfT;
    if (medium->sampleTruncated(tMax, uc, ud, t, pdfT)) {
        Vec3f p = ray(t);
        const MediumVertex v(LightContext(p, Vec3f(0), phaseSampling_), wo, medium);
        Color3 Ld = sampleLight(scene, lights, sampler, v, [&](const Light *l, float lightPdf, float phasePdf, bool delta) {
            float pl = lightPdf / lights.pmf(l, p);  // the light's own density (1 if delta)
            return mis_(pdfT * lightPdf, phaseSampling_ && !delta ? pdfT * phasePdf : 0, pdfB(l, t) * pl);
        });
        ScatterSample s;
        if (phaseSampling_ && v.sample(sampler, s))
            Ld += phaseEmission(scene, v.context(), s.wi, medium, [&](const Light *l, float pl) {
                return mis_(pdfT * s.pdf, pdfT * lights.pmf(l, p) * pl, pdfB(l, t) * pl);
            });
        L += medium->transmittance(t) * medium->sigmaS() * Ld / pdfT;
    }

    // Technique B.
    if (!equiangular_ || positionalLights_.empty()) return L;
    auto techniqueB = [&](const Light *light, float pmfB, float ue, Vec2f u, float ul) {
        Vec3f c;
        float te, pdfE;
        if (!light || !(pmfB > 0) || !light->position(c)) return Color3(0);
        if (!Equiangular(ray.o, ray.d, c, tMax).sample(ue, te, pdfE)) return Color3(0);
        Vec3f p = ray(te);
        float pA = medium->pdfTruncated(tMax, te);
        const MediumVertex v(p, wo, medium);
        auto weight = [&](const Light *l, float lightPdf, float phasePdf, bool delta) {
            float pl = lightPdf / pmfB;  // the light's own density (1 if delta)
            return mis_(lightPdf * pdfE, pA * lights.pmf(l, p) * pl, phaseSampling_ && !delta ? pA * phasePdf : 0);
        };
        // The light sample comes back divided by pmfB times the light's density; the
        // point's density pdfE completes that of technique B.
        return medium->transmittance(te) * medium->sigmaS() * sampleOneLight(scene, light, pmfB, u, ul, v, weight) / pdfE;
    };
    if (positionalLights_.all()) {
        for (const Light *l : positionalLights_.lights()) {
            float ue = sampler.next1D();
            Vec2f u = sampler.next2D();
            L += techniqueB(l, 1, ue, u, sampler.next1D());
        }
        return L;
    }
    float pick = sampler.next1D(), ue = sampler.next1D();
    Vec2f u = sampler.next2D();
    float ul = sampler.next1D();
    float pmfB;
    const Light *light = positionalLights_.sample(pick, ray.o, &pmfB);
    return L + techniqueB(light, pmfB, ue, u, ul);
}

}  // namespace musa
