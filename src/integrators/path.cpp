// The path tracers. One loop, four strategies for finding light:
//   mats    - BSDF sampling only; emission counts where a path happens to hit it.
//   nee     - a light sample (next-event estimation) at every non-specular vertex;
//             emission hit by the BSDF sample counts only after a specular bounce.
//   mis     - both, weighted by the power heuristic (Veach 1995).
//   mixture - darts' path_tracer_mixture: each next direction is drawn from the mixture,
//             half and half, of BSDF sampling and light sampling, and weighted by the
//             mixture's density (one-sample MIS, balance heuristic); emission counts
//             wherever the path finds it. The light half's density of a direction counts
//             every light that could have drawn it, occluded or not (a ray through the
//             emitters alone finds them). Delta lights, which no direction finds, get a
//             light sample of their own.
// Infinite lights (environment map, colour background) are lights like the others.
// max_bounces as in darts: 1 = direct lighting only. Russian roulette from rr_depth.
// light_sampler picks one light per light sample (by power, or uniformly) or takes all of
// them. "regularize" (pbrt-v4's path regularisation) widens near-specular microfacet lobes
// after the first non-specular bounce.
//
// In media (volpath), rays carry their medium and switch it at interfaces; free-flight
// sampling decides between scattering and reaching the next surface. Direct light at a
// point in a medium comes, by default ("in_scatter": "mis"), as in pbrt-v4: a light sample
// at every real scattering event, combined by MIS with the phase-function sample, whose
// emission found later (through any number of interfaces) is weighted against the light
// sample taken at that scattering vertex. "in_scatter": "forced" instead estimates direct
// light once per medium segment at a transmittance-distributed point, from a light sample
// and a phase sample combined by MIS (better for thin, sunlit haze, where real scattering
// events are rare), plus ("equiangular") a point drawn toward a light with a position, for
// haze close to small lights. Scattering events in media do not count
// toward max_bounces: Russian roulette ends long walks in dense media without the bias of a
// depth cap (max_medium_bounces sets a cap if wanted).
#include <cmath>
#include "integrators/factories.h"
#include "lights/light_sampler.h"
#include "materials/material.h"
#include "media/equiangular.h"
#include "media/medium.h"
#include "scene/scene.h"

namespace musa {

namespace {

enum class Strategy { Mats, Nee, Mis, Mixture };

class PathIntegrator final : public Integrator {
public:
    PathIntegrator(Strategy s, PathSettings settings, float power, LightSampler::Mode lightMode, bool forcedInScatter,
                   bool equiangular, bool regularize)
        : strategy_(s), settings_(settings), power_(power), lightMode_(lightMode),
          forcedInScatter_(forcedInScatter && (s == Strategy::Nee || s == Strategy::Mis)),
          equiangular_(equiangular && forcedInScatter_),
          regularize_(regularize) {}

    bool samplesLights() const override { return strategy_ != Strategy::Mats; }
    std::unique_ptr<const Integrator> prepare(const Scene &scene) const override {
        auto ready = std::make_unique<PathIntegrator>(*this);
        ready->preprocess(scene);
        return ready;
    }

    void preprocess(const Scene &scene) {
        if (strategy_ == Strategy::Mixture) {
            preprocessMixture(scene);
        } else {
            // With "mis", every light sample has a BSDF or phase sample beside it, which
            // finds a uniform background at least as well: such lights are left to it
            // (their emission then has MIS weight 1), and light samples go to the others.
            std::vector<LightPtr> sampled;
            for (const LightPtr &l : scene.lights)
                if (!(strategy_ == Strategy::Mis && l->foundAsWellByScattering())) sampled.push_back(l);
            lights_ = LightSampler(sampled, lightMode_);
        }
        std::vector<LightPtr> positional;
        Vec3f c;
        for (const LightPtr &l : scene.lights)
            if (l->position(c)) positional.push_back(l);
        // (technique B picks a light for a whole segment, not for a point: no BVH)
        positionalLights_ = LightSampler(positional, lightMode_ == LightSampler::Mode::Bvh ? LightSampler::Mode::Power : lightMode_);
    }

    Color3 Li(const Scene &scene, Sampler &sampler, const Ray &cameraRay) const override {
        Color3 L(0), beta(1);
        Ray ray = cameraRay;
        bool specular = true;  // the camera ray counts as specular: nothing sampled it
        float prevPdf = 0;
        LightContext prev(ray.o);  // the last vertex, which the lights were chosen for
        const Medium *medium = scene.cameraMedium;
        int depth = 0;        // surface bounces so far
        int mediumDepth = 0;  // scattering events in media so far
        bool nonSpecularBefore = false;  // a diffuse or glossy bounce, or a medium scattering event, so far
        // With forced in-scattering, a real scattering vertex in a segment that had the
        // forced light sample skips its own light sample, and emission its phase sample
        // finds directly is not counted: both belong to the forced estimate.
        bool directFromScatterCovered = false;
        // One record for the whole path, not one per vertex: zeroing ~160 bytes per vertex
        // showed as 2% of a Cornell box's time. Every hit writes every field of it
        // (tested: Scene.EveryHitWritesTheWholeRecord).
        SurfaceHit h;
        for (int events = 0; events < kMaxEvents; ++events) {
            bool hit = scene.intersect(ray, h);

            // Free flight through the current medium: scatter inside it, or reach the hit.
            // (closed forms: homogeneous media only)
            bool forcedSegment = forcedInScatter_ && medium && medium->homogeneous() && mediumDepth < settings_.maxMediumBounces;
            if (forcedSegment) L += beta * forcedInScatter(scene, sampler, ray, hit ? h.t : INFINITY, medium);
            if (medium) {
                MediumSample ms = medium->sample(ray, hit ? h.t : INFINITY, sampler.next1D(), sampler.next1D());
                beta *= ms.weight;
                if (beta.isBlack()) break;
                if (ms.scattered) {
                    if (mediumDepth >= settings_.maxMediumBounces) break;
                    Vec3f p = ray(ms.t), wo = -ray.d;
                    const HenyeyGreenstein &phase = medium->phase();
                    auto phaseValue = [&](const Vec3f &wi, float &pdf) {
                        pdf = phase.eval(wo, wi);
                        return Color3(pdf);
                    };
                    auto shadowRay = [&](const Vec3f &wi, float dist, const Vec3f &target) {
                        return mediumShadowRay(p, wi, dist, target);
                    };
                    Vec3f wi;
                    if (strategy_ == Strategy::Mixture) {
                        L += beta * sampleDeltaLights(scene, sampler, p, medium, phaseValue, shadowRay);
                        bool delta;
                        if (!sampleMixture(scene, sampler, p, phaseValue, [&](Vec3f &w, Color3 &weight, float &pdf, bool &d) {
                                pdf = phase.sample(wo, sampler.next2D(), w);
                                weight = Color3(1);
                                d = false;
                                return pdf > 0;
                            }, [&](const Vec3f &w) { return Ray(p, w); }, wi, beta, delta))
                            break;
                        prevPdf = 0;
                    } else {
                        if (strategy_ != Strategy::Mats && !forcedSegment)
                            L += beta * sampleLight(scene, sampler, misContext(p), medium, phaseValue, shadowRay);
                        prevPdf = phase.sample(wo, sampler.next2D(), wi);  // weight 1
                    }
                    directFromScatterCovered = forcedSegment;
                    specular = false;
                    nonSpecularBefore = true;
                    prev = misContext(p);
                    ++mediumDepth;
                    if (!mediumRoulette(mediumDepth, beta, sampler)) break;
                    ray = Ray(p, wi);
                    continue;
                }
            }

            if (!hit) {
                if (directFromScatterCovered) break;
                for (const Light *l : scene.infiniteLights()) {
                    float lightPdf = 0;
                    Color3 Le = l->LeAndPdf(ray.d, prev, weighsEmission(specular) ? &lightPdf : nullptr);
                    if (!Le.isBlack()) L += beta * Le * emissionWeight(specular, prevPdf, prev, l, lightPdf);
                }
                break;
            }
            const Material &m = *h.material;
            if (m.isInterface()) {  // a medium boundary or transparent surface: pass straight through
                beta *= m.transparency(h);
                if (beta.isBlack()) break;
                medium = scene.mediumAfter(h, ray.d, medium);
                // Start exactly at the crossing (tmin skips the surface itself), so the
                // next medium segment is measured from the boundary.
                ray = continueRay(h, ray.d);
                continue;
            }
            faceViewer(m, h);
            Vec3f wo = h.shading.toLocal(h.toViewer);
            h.regularize = regularize_ && nonSpecularBefore;

            if (m.isEmissive() && !directFromScatterCovered) {
                Color3 Le = m.emitted(h, wo);
                const Light *light = scene.areaLight(h.shape);
                if (!Le.isBlack()) {
                    float lightPdf = weighsEmission(specular) && light ? light->pdf(prev, normalize(ray.d), &h) : 0;
                    L += beta * Le * emissionWeight(specular, prevPdf, prev, light, lightPdf);
                }
            }
            directFromScatterCovered = false;
            if (depth >= settings_.maxBounces) break;

            auto bsdfValue = [&](const Vec3f &wiWorld, float &pdf) {
                if (!geometricallyConsistent(h, m, wiWorld)) {
                    pdf = 0;
                    return Color3(0);
                }
                Vec3f wi = h.shading.toLocal(wiWorld);
                pdf = m.pdf(h, wo, wi);
                return m.eval(h, wo, wi);
            };
            auto shadowRay = [&](const Vec3f &wi, float dist, const Vec3f &target) {
                return std::isinf(dist) ? spawnRay(h, wi) : spawnRayTo(h, target);
            };
            const Medium *lightMedium = scene.mediumAfter(h, h.toViewer, medium);
            const LightContext at = misContext(h.p, h.ng);
            Vec3f wiWorld;
            if (strategy_ == Strategy::Mixture) {
                if (!m.isDeltaOnly()) L += beta * sampleDeltaLights(scene, sampler, h.p, lightMedium, bsdfValue, shadowRay);
                bool delta;
                auto bsdfSample = [&](Vec3f &w, Color3 &weight, float &pdf, bool &d) {
                    BSDFSample bs;
                    Vec2f u = sampler.next2D();
                    float uc = sampler.next1D();
                    if (!m.sample(h, wo, u, uc, bs)) return false;
                    w = h.shading.toWorld(bs.wi);
                    weight = bs.weight;
                    pdf = bs.pdf;
                    d = bs.delta;
                    return geometricallyConsistent(h, m, w);
                };
                if (!sampleMixture(scene, sampler, {h.p, h.ng}, bsdfValue, bsdfSample, [&](const Vec3f &w) { return spawnRay(h, w); },
                                   wiWorld, beta, delta, m.isDeltaOnly()))
                    break;
                specular = delta;
                nonSpecularBefore = nonSpecularBefore || !delta;
                prevPdf = 0;
            } else {
                if (strategy_ != Strategy::Mats && !m.isDeltaOnly())
                    L += beta * sampleLight(scene, sampler, at, lightMedium, bsdfValue, shadowRay);
                BSDFSample bs;
                Vec2f u = sampler.next2D();
                float uc = sampler.next1D();
                if (!m.sample(h, wo, u, uc, bs)) break;
                wiWorld = h.shading.toWorld(bs.wi);
                if (!geometricallyConsistent(h, m, wiWorld)) break;
                beta *= bs.weight;
                specular = bs.delta;
                nonSpecularBefore = nonSpecularBefore || !bs.delta;
                prevPdf = bs.pdf;
            }
            if (beta.isBlack()) break;
            prev = at;
            medium = scene.mediumAfter(h, wiWorld, medium);
            ++depth;
            if (!russianRoulette(depth, beta, sampler)) break;
            ray = spawnRay(h, wiWorld);
        }
        return L;
    }

private:
    /// The forced in-scattering estimate for one medium segment [0, tMax) of `ray`: the
    /// direct light scattered toward the ray's origin, integrated over the segment.
    /// Technique A draws a point in proportion to transmittance and there takes a light
    /// sample and, for "mis", a phase sample (followed through medium interfaces to the
    /// emitter it reaches; it finds the sky through a window that light samples drawn
    /// toward the sun rarely do). Technique B ("equiangular", on by default) picks a light
    /// that has a position, draws a point equiangularly toward it (media/equiangular.h)
    /// and there samples that light: haze close to a small bright light. Each sample is
    /// weighted by the power heuristic over the joint densities of (distance, direction)
    /// of the techniques that could have drawn it.
    Color3 forcedInScatter(const Scene &scene, Sampler &sampler, const Ray &ray, float tMax, const Medium *medium) const {
        const HenyeyGreenstein &phase = medium->phase();
        const Vec3f wo = -ray.d;
        const bool phaseSampling = strategy_ == Strategy::Mis;
        // Density with which technique B draws the point at distance t for light l, with
        // its pick of l (0 for lights B does not sample).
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
            const LightContext at = misContext(p);  // (phase sampling is on with "mis")
            Color3 Ld = sampleLight(scene, sampler, at, medium, [&](const Vec3f &wi, float &ppdf) {
                ppdf = phase.eval(wo, wi);
                return Color3(ppdf);
            }, [&](const Vec3f &wi, float dist, const Vec3f &target) { return mediumShadowRay(p, wi, dist, target); },
            [&](const Light *l, float lightPdf, float phasePdf, bool delta) {
                float pl = lightPdf / lights_.pmf(l, p);  // the light's own density (1 if delta)
                return misWeight(pdfT * lightPdf, phaseSampling && !delta ? pdfT * phasePdf : 0, pdfB(l, t) * pl);
            });
            Vec3f wi;
            float phasePdf = phaseSampling ? phase.sample(wo, sampler.next2D(), wi) : 0;  // weight 1
            if (phasePdf > 0) Ld += phaseEmission(scene, at, wi, medium, [&](const Light *l, float pl) {
                return misWeight(pdfT * phasePdf, pdfT * lights_.pmf(l, p) * pl, pdfB(l, t) * pl);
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
            auto scatter = [&](const Vec3f &wi, float &ppdf) {
                ppdf = phase.eval(wo, wi);
                return Color3(ppdf);
            };
            auto shadowRay = [&](const Vec3f &wi, float dist, const Vec3f &target) { return mediumShadowRay(p, wi, dist, target); };
            auto weight = [&](const Light *l, float lightPdf, float phasePdf, bool delta) {
                float pl = lightPdf / pmfB;  // the light's own density (1 if delta)
                return misWeight(lightPdf * pdfE, pA * lights_.pmf(l, p) * pl, phaseSampling && !delta ? pA * phasePdf : 0);
            };
            // The light sample comes back divided by pmfB times the light's density; the
            // point's density pdfE completes that of technique B.
            return medium->transmittance(te) * medium->sigmaS() *
                   sampleOneLight(scene, light, pmfB, u, ul, p, medium, scatter, shadowRay, weight) / pdfE;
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

    /// Emission a phase-sampled direction wi from at.p reaches, through medium interfaces,
    /// times transmittance; `weight(light, pdf)` gives its MIS weight from the light and
    /// the light's solid-angle density of wi.
    template <class Weight>
    Color3 phaseEmission(const Scene &scene, const LightContext &at, const Vec3f &wi, const Medium *medium,
                         Weight weight) const {
        const Vec3f &p = at.p;
        SurfaceHit h;
        Color3 Tr, Ld(0);
        Ray r(p, wi);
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

    /// A shadow ray from a point in a medium toward a light sample.
    static Ray mediumShadowRay(const Vec3f &p, const Vec3f &wi, float dist, const Vec3f &target) {
        return std::isinf(dist) ? Ray(p, wi) : Ray(p, target - p, 0, 1 - 1e-4f);
    }

    /// Shading normals (interpolated, normal- or bump-mapped) can put a reflected
    /// direction on the other side of the actual surface. A two-sided material's wi must
    /// reflect (or, for a pass-through part, go through) about the geometric normal as it
    /// does about the shading normal, or the light would leak through the surface; such
    /// directions carry nothing.
    static bool geometricallyConsistent(const SurfaceHit &h, const Material &m, const Vec3f &wi) {
        if (!m.twoSided()) return true;  // transmissive materials choose their own side
        bool reflects = dot(wi, h.shading.n) * dot(h.toViewer, h.shading.n) > 0;
        return (dot(wi, h.ng) * dot(h.toViewer, h.ng) > 0) == reflects;
    }

    /// The context of a light sample taken at p (normal n on a surface) and of the MIS pdf
    /// of what the BSDF or phase sample from there finds: with "mis", the scattering sample
    /// covers every direction it scatters into, so lights may leave to it the directions
    /// they light only dimly (LightContext::allowIncompletePdf).
    LightContext misContext(const Vec3f &p, const Vec3f &n = Vec3f(0)) const {
        return LightContext(p, n, strategy_ == Strategy::Mis);
    }

    float mis(float a, float b) const { return misWeight(a, b, 0); }
    /// The heuristic's weight of a sample with density a against techniques with b and c.
    float misWeight(float a, float b, float c) const {
        if (power_ == 1) return a / (a + b + c);
        float pa, pb, pc;
        if (power_ == 2) {  // the default: no pow on the hot path
            pa = a * a, pb = b * b, pc = c * c;
        } else {
            pa = std::pow(a, power_), pb = std::pow(b, power_), pc = c > 0 ? std::pow(c, power_) : 0;
        }
        if (!std::isfinite(pa)) return 1;
        return pa / (pa + pb + pc);
    }

    /// Whether emission found by a BSDF sample is MIS-weighted, so needs the light's pdf.
    bool weighsEmission(bool specular) const { return strategy_ == Strategy::Mis && !specular; }
    /// Weight of emission on `light` found by the BSDF sample (pdf prevPdf) from `from`,
    /// whose direction the light samples with solid-angle density lightPdf (read only if
    /// weighsEmission).
    float emissionWeight(bool specular, float prevPdf, const LightContext &from, const Light *light, float lightPdf) const {
        if (strategy_ == Strategy::Mats || strategy_ == Strategy::Mixture || specular) return 1;
        if (strategy_ == Strategy::Nee) return light ? 0 : 1;  // lights were sampled; others can't be
        if (!light) return 1;
        return mis(prevPdf, lights_.pmf(light, from) * lightPdf);
    }

    /// Russian roulette after a scattering event in a medium (pbrt-v4's rule): only a
    /// throughput below 1 can end the walk, so walks in dense, bright media are not cut
    /// short and then over-weighted.
    bool mediumRoulette(int mediumDepth, Color3 &beta, Sampler &sampler) const {
        if (mediumDepth < settings_.rrDepth) return true;
        float q = beta.maxComponent();
        if (q >= 1) return true;
        if (sampler.next1D() >= q) return false;
        beta *= 1 / q;
        return true;
    }

    /// Russian roulette on the throughput from rr_depth bounces on; false ends the path.
    bool russianRoulette(int depth, Color3 &beta, Sampler &sampler) const {
        if (depth < settings_.rrDepth) return true;
        float q = std::min(0.95f, beta.maxComponent());
        if (sampler.next1D() >= q) return false;
        beta *= 1 / q;
        return true;
    }

    /// One light sample from point at.p in `medium`: f * L * Tr / pdf, MIS-weighted for
    /// "mis". `scatter(wi, pdf)` returns the BSDF or phase value (cosine included) and its
    /// sampling density; `shadowRay(wi, dist, target)` builds the visibility ray.
    template <class Scatter, class ShadowRay>
    Color3 sampleLight(const Scene &scene, Sampler &sampler, const LightContext &at, const Medium *medium, Scatter scatter,
                       ShadowRay shadowRay) const {
        return sampleLight(scene, sampler, at, medium, scatter, shadowRay,
                           [&](const Light *, float lightPdf, float scatterPdf, bool delta) {
                               return strategy_ == Strategy::Mis && !delta ? mis(lightPdf, scatterPdf) : 1.0f;
                           });
    }
    /// The same with the weight given by `weight(light, lightPdf, scatterPdf, delta)`,
    /// lightPdf including the light's pick.
    /// With the "all" light sampler, one sample of every light, summed.
    template <class Scatter, class ShadowRay, class Weight>
    Color3 sampleLight(const Scene &scene, Sampler &sampler, const LightContext &at, const Medium *medium, Scatter scatter,
                       ShadowRay shadowRay, Weight weight) const {
        if (lights_.all()) {
            Color3 sum(0);
            for (const Light *l : lights_.lights()) {
                Vec2f u = sampler.next2D();
                sum += sampleOneLight(scene, l, 1, u, sampler.next1D(), at, medium, scatter, shadowRay, weight);
            }
            return sum;
        }
        float pick = sampler.next1D();
        Vec2f u = sampler.next2D();
        float uc = sampler.next1D();
        float pmf;
        const Light *light = lights_.sample(pick, at, &pmf);
        return sampleOneLight(scene, light, pmf, u, uc, at, medium, scatter, shadowRay, weight);
    }
    /// A sample of `light`, chosen with probability pmf.
    template <class Scatter, class ShadowRay, class Weight>
    Color3 sampleOneLight(const Scene &scene, const Light *light, float pmf, Vec2f u, float uc, const LightContext &at,
                          const Medium *medium, Scatter &scatter, ShadowRay &shadowRay, Weight &weight) const {
        if (!light || !(pmf > 0)) return Color3(0);
        LightSample ls;
        if (!light->sample(at, u, uc, ls) || !(ls.pdf > 0) || ls.L.isBlack()) return Color3(0);
        float scatterPdf;
        Color3 f = scatter(ls.wi, scatterPdf);
        if (f.isBlack()) return Color3(0);
        Ray shadow = shadowRay(ls.wi, ls.dist, ls.p);
        Color3 Tr(1);
        if (scene.shadowsCrossSurfaces()) {
            Tr = scene.transmittance(shadow, medium);
            if (Tr.isBlack()) return Color3(0);
        } else if (scene.occluded(shadow)) {
            return Color3(0);
        }
        float lightPdf = pmf * ls.pdf;
        return f * ls.L * Tr * (weight(light, lightPdf, scatterPdf, ls.delta) / lightPdf);
    }

    /// The mixture strategy's lights: those a direction can find (sampled by power or
    /// uniformly, in lights_), the delta ones apart, and the emissive shapes alone in a
    /// BVH of their own, so that the light half's density of a direction counts every
    /// light along it.
    void preprocessMixture(const Scene &scene) {
        std::vector<LightPtr> found;
        deltaLights_.clear();
        for (const LightPtr &l : scene.lights) {
            if (l->isDelta()) deltaLights_.push_back(l.get());
            else found.push_back(l);
        }
        lights_ = LightSampler(found, lightMode_ == LightSampler::Mode::All ? LightSampler::Mode::Power : lightMode_);
        std::vector<ShapePtr> emitters;
        for (const ShapePtr &s : scene.shapes)
            if (scene.areaLight(s.get())) emitters.push_back(s);
        emitters_ = std::make_shared<EmbreeScene>();
        emitters_->build(emitters);
    }

    /// The density (solid angle) with which the mixture's light half draws direction wi
    /// from at.p: every light that could have drawn it, whatever lies between. `probe` is the
    /// ray from at.p along wi (offset off the surface at.p lies on).
    float lightDirectionPdf(const Scene &scene, const LightContext &at, const Vec3f &wi, Ray probe) const {
        float pdf = 0;
        for (const Light *l : scene.infiniteLights())
            if (!l->isDelta()) pdf += lights_.pmf(l, at) * l->pdf(at, wi, nullptr);
        for (int i = 0; i < 64; ++i) {  // every emitter surface along the line
            SurfaceHit h;
            if (!emitters_->intersect(probe, h)) break;
            if (const Light *l = scene.areaLight(h.shape)) pdf += lights_.pmf(l, at) * l->pdf(at, wi, &h);
            probe = Ray(offsetRayOrigin(h, probe.d), probe.d);
        }
        return pdf;
    }

    /// The mixture strategy's next direction from at.p: with probability 1/2 (1 for a purely
    /// specular material, or with no lights a direction can find) the scattering
    /// function's own sample, else a light sample; weighted by value / mixture density.
    /// Multiplies beta by that weight; false if no direction was drawn.
    template <class Value, class Sample, class Probe>
    bool sampleMixture(const Scene &scene, Sampler &sampler, const LightContext &at, Value &&value, Sample &&sampleScatter,
                       Probe probe, Vec3f &wi, Color3 &beta, bool &delta, bool scatterOnly = false) const {
        float pScatter = scatterOnly || lights_.empty() ? 1.0f : 0.5f;
        float pick = sampler.next1D();
        delta = false;
        float scatterPdf = 0;
        Color3 f;
        if (pick < pScatter) {
            Color3 weight;
            if (!sampleScatter(wi, weight, scatterPdf, delta)) return false;
            if (delta) {  // only this half draws it: its weight over the chance of this half
                beta *= weight / pScatter;
                return true;
            }
            f = value(wi, scatterPdf);
        } else {
            float pmf, uc = sampler.next1D();
            Vec2f u = sampler.next2D();
            const Light *light = lights_.sample(sampler.next1D(), at, &pmf);
            LightSample ls;
            if (!light || !light->sample(at, u, uc, ls) || !(ls.pdf > 0)) return false;
            wi = ls.wi;
            f = value(wi, scatterPdf);
        }
        if (f.isBlack()) return false;
        float pdf = pScatter * scatterPdf;
        if (pScatter < 1) pdf += (1 - pScatter) * lightDirectionPdf(scene, at, wi, probe(wi));
        if (!(pdf > 0)) return false;
        beta *= f / pdf;
        return true;
    }

    /// The mixture strategy's light samples of the delta lights (which no direction finds):
    /// one of each, unweighted.
    template <class Scatter, class ShadowRay>
    Color3 sampleDeltaLights(const Scene &scene, Sampler &sampler, const Vec3f &p, const Medium *medium,
                             Scatter &scatter, ShadowRay &shadowRay) const {
        Color3 sum(0);
        auto one = [](const Light *, float, float, bool) { return 1.0f; };
        for (const Light *l : deltaLights_) {
            Vec2f u = sampler.next2D();
            sum += sampleOneLight(scene, l, 1, u, sampler.next1D(), p, medium, scatter, shadowRay, one);
        }
        return sum;
    }

    static constexpr int kMaxEvents = 1 << 22;  // a guard against endless walks (e.g. lossless unbounded haze)
    Strategy strategy_;
    PathSettings settings_;
    float power_;
    LightSampler::Mode lightMode_;
    bool forcedInScatter_;
    bool equiangular_;
    bool regularize_;
    LightSampler lights_;
    LightSampler positionalLights_;  // the lights technique B of the forced estimate draws toward
    std::vector<const Light *> deltaLights_;  // mixture: the lights no direction finds
    std::shared_ptr<EmbreeScene> emitters_;    // mixture: the emissive shapes alone
};

IntegratorPtr create(Strategy s, const Props &p) {
    PathSettings settings = readPathSettings(p);
    // Every strategy reads every key, so a scene switches integrators by its type alone;
    // and forced in-scattering, in any of them, takes light samples and weighs its
    // techniques by the power heuristic.
    float power = p.getPositive({"power"}, 2);
    LightSampler::Mode lightMode = LightSampler::Mode::Power;
    {
        std::string ls = p.getString({"light_sampler"}, "power");
        if (ls != "power" && ls != "uniform" && ls != "all" && ls != "bvh")
            p.fail("expected light_sampler \"power\", \"bvh\", \"uniform\" or \"all\", got \"" + ls + "\"", {"light_sampler"});
        lightMode = ls == "uniform" ? LightSampler::Mode::Uniform
                    : ls == "all"   ? LightSampler::Mode::All
                    : ls == "bvh"   ? LightSampler::Mode::Bvh
                                    : LightSampler::Mode::Power;
        if (s == Strategy::Mixture && lightMode == LightSampler::Mode::All)
            p.fail("the mixture draws one direction per vertex: expected light_sampler \"power\", \"bvh\" or \"uniform\"",
                   {"light_sampler"});
    }
    std::string inScatter = p.getString({"in_scatter"}, "mis");
    if (inScatter != "mis" && inScatter != "forced")
        p.fail("expected in_scatter \"mis\" or \"forced\", got \"" + inScatter + "\"", {"in_scatter"});
    bool equiangular = p.getBool({"equiangular"}, true);
    bool regularize = p.getBool({"regularize"}, false);
    return std::make_shared<PathIntegrator>(s, settings, power, lightMode, inScatter == "forced", equiangular, regularize);
}

}  // namespace

IntegratorPtr createPathMatsIntegrator(const Props &p, LoadContext &) { return create(Strategy::Mats, p); }
IntegratorPtr createPathNeeIntegrator(const Props &p, LoadContext &) { return create(Strategy::Nee, p); }
IntegratorPtr createPathMisIntegrator(const Props &p, LoadContext &) { return create(Strategy::Mis, p); }
IntegratorPtr createPathMixtureIntegrator(const Props &p, LoadContext &) { return create(Strategy::Mixture, p); }

}  // namespace musa
