// The path tracers: one bounce loop (PathIntegrator below), templated on the strategy that
// finds light (integrators/path_strategies.h: mats, nee, mis; integrators/mixture.h:
// darts' mixture), so each strategy's choices cost no branch on the hot path.
// Infinite lights (environment map, colour background) are lights like the others.
// max_bounces as in darts: 1 = direct lighting only. Russian roulette from rr_depth.
// light_sampler picks one light per light sample (by power, or uniformly) or takes all of
// them. "regularize" (pbrt-v4's path regularisation) widens near-specular microfacet lobes
// after the first non-specular bounce.
//
// In media (volpath), rays carry their medium and switch it at interfaces; free-flight
// sampling decides between scattering and reaching the next surface. A scattering event
// in a medium is a vertex like a surface's (integrators/path_vertex.h), so direct light
// there comes, by default ("in_scatter": "mis"), as in pbrt-v4: a light sample at every
// real scattering event, combined by MIS with the phase-function sample, whose emission
// found later (through any number of interfaces) is weighted against the light sample
// taken at that scattering vertex. "in_scatter": "forced" (nee and mis) instead estimates
// direct light once per medium segment (integrators/forced_inscatter.h). Scattering
// events in media do not count toward max_bounces: Russian roulette ends long walks in
// dense media without the bias of a depth cap (max_medium_bounces sets a cap if wanted).
#include <cmath>
#include <optional>
#include "integrators/factories.h"
#include "integrators/forced_inscatter.h"
#include "integrators/mixture.h"
#include "integrators/path_strategies.h"

namespace musa {

namespace {

template <class Strategy>
class PathIntegrator final : public Integrator {
public:
    PathIntegrator(Strategy strategy, PathSettings settings, LightSampler::Mode lightMode,
                   std::optional<ForcedInScatter> forced, bool regularize)
        : strategy_(std::move(strategy)), settings_(settings), lightMode_(lightMode), forced_(std::move(forced)),
          regularize_(regularize) {}

    bool samplesLights() const override { return Strategy::kSamplesLights; }
    std::unique_ptr<const Integrator> prepare(const Scene &scene) const override {
        auto ready = std::make_unique<PathIntegrator>(*this);
        ready->strategy_.prepare(scene, lightMode_);
        if (ready->forced_) ready->forced_->prepare(scene, lightMode_);
        return ready;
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
        ScatterSample next;
        for (int events = 0; events < kMaxEvents; ++events) {
            bool hit = scene.intersect(ray, h);

            // Free flight through the current medium: scatter inside it, or reach the hit.
            // (closed forms: homogeneous media only)
            bool forcedSegment = forced_ && medium && medium->homogeneous() && mediumDepth < settings_.maxMediumBounces;
            if (forcedSegment) L += beta * forced_->estimate(scene, strategy_.lights(), sampler, ray, hit ? h.t : INFINITY, medium);
            if (medium) {
                // The draws in a fixed order (as arguments, their order would be the
                // compiler's): the distance's, then the channel's.
                const float uDistance = sampler.next1D(), uChannel = sampler.next1D();
                MediumSample ms = medium->sample(ray, hit ? h.t : INFINITY, uChannel, uDistance);
                beta *= ms.weight;
                if (beta.isBlack()) break;
                if (ms.scattered) {
                    if (mediumDepth >= settings_.maxMediumBounces) break;
                    const MediumVertex v(context(ray(ms.t)), -ray.d, medium);
                    if (Strategy::kSamplesLights && !forcedSegment) L += beta * strategy_.direct(scene, sampler, v);
                    if (!strategy_.scatter(scene, sampler, v, next)) break;
                    beta *= next.weight;
                    prevPdf = next.pdf;
                    directFromScatterCovered = forcedSegment;
                    specular = false;
                    nonSpecularBefore = true;
                    prev = v.context();
                    ++mediumDepth;
                    if (!mediumRoulette(mediumDepth, beta, sampler)) break;
                    ray = v.probe(next.wi);
                    continue;
                }
            }

            if (!hit) {
                if (directFromScatterCovered) break;
                for (const Light *l : scene.infiniteLights()) {
                    float lightPdf = 0;
                    Color3 Le = l->LeAndPdf(ray.d, prev, strategy_.weighsEmission(specular) ? &lightPdf : nullptr);
                    if (!Le.isBlack()) L += beta * Le * strategy_.emissionWeight(specular, prevPdf, prev, l, lightPdf);
                }
                break;
            }
            const Material &m = *h.material;
            if (m.isInterface()) {  // a medium boundary or transparent surface: pass straight through
                beta *= m.transparency(h);
                if (beta.isBlack()) break;
                medium = scene.mediumAfter(h, ray.d, medium);
                // From just past the crossing, so the next medium segment is measured
                // from the boundary.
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
                    float lightPdf =
                        strategy_.weighsEmission(specular) && light ? light->pdf(prev, normalize(ray.d), &h) : 0;
                    L += beta * Le * strategy_.emissionWeight(specular, prevPdf, prev, light, lightPdf);
                }
            }
            directFromScatterCovered = false;
            if (depth >= settings_.maxBounces) break;

            const SurfaceVertex v(h, m, wo, context(h.p, h.ng), scene.mediumAfter(h, h.toViewer, medium));
            if (Strategy::kSamplesLights && !v.deltaOnly()) L += beta * strategy_.direct(scene, sampler, v);
            if (!strategy_.scatter(scene, sampler, v, next)) break;
            beta *= next.weight;
            specular = next.delta;
            nonSpecularBefore = nonSpecularBefore || !next.delta;
            prevPdf = next.pdf;
            if (beta.isBlack()) break;
            prev = v.context();
            medium = scene.mediumAfter(h, next.wi, medium);
            ++depth;
            if (!russianRoulette(depth, beta, sampler)) break;
            ray = v.probe(next.wi);
        }
        return L;
    }

private:
    /// The light context of a vertex at p (normal n on a surface).
    static LightContext context(const Vec3f &p, const Vec3f &n = Vec3f(0)) {
        return LightContext(p, n, Strategy::kIncompleteLightPdf);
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

    static constexpr int kMaxEvents = 1 << 22;  // a guard against endless walks (e.g. lossless unbounded haze)
    Strategy strategy_;
    PathSettings settings_;
    LightSampler::Mode lightMode_;
    std::optional<ForcedInScatter> forced_;
    bool regularize_;
};

enum class Kind { Mats, Nee, Mis, Mixture };

IntegratorPtr create(Kind kind, const Props &p) {
    PathSettings settings = readPathSettings(p);
    // Every strategy reads every key, so a scene switches integrators by its type alone;
    // and forced in-scattering, in any of them, takes light samples and weighs its
    // techniques by the power heuristic.
    MisHeuristic mis{p.getPositive({"power"}, 2)};
    LightSampler::Mode lightMode = LightSampler::Mode::Power;
    {
        std::string ls = p.getString({"light_sampler"}, "power");
        if (ls != "power" && ls != "uniform" && ls != "all" && ls != "bvh")
            p.fail("expected light_sampler \"power\", \"bvh\", \"uniform\" or \"all\", got \"" + ls + "\"", {"light_sampler"});
        lightMode = ls == "uniform" ? LightSampler::Mode::Uniform
                    : ls == "all"   ? LightSampler::Mode::All
                    : ls == "bvh"   ? LightSampler::Mode::Bvh
                                    : LightSampler::Mode::Power;
        if (kind == Kind::Mixture && lightMode == LightSampler::Mode::All)
            p.fail("the mixture draws one direction per vertex: expected light_sampler \"power\", \"bvh\" or \"uniform\"",
                   {"light_sampler"});
    }
    std::string inScatter = p.getString({"in_scatter"}, "mis");
    if (inScatter != "mis" && inScatter != "forced")
        p.fail("expected in_scatter \"mis\" or \"forced\", got \"" + inScatter + "\"", {"in_scatter"});
    bool equiangular = p.getBool({"equiangular"}, true);
    bool regularize = p.getBool({"regularize"}, false);
    std::optional<ForcedInScatter> forced;
    if (inScatter == "forced" && (kind == Kind::Nee || kind == Kind::Mis))
        forced.emplace(kind == Kind::Mis, equiangular, mis);
    switch (kind) {
    case Kind::Mats: return std::make_shared<PathIntegrator<MatsStrategy>>(MatsStrategy(), settings, lightMode, forced, regularize);
    case Kind::Nee: return std::make_shared<PathIntegrator<NeeStrategy>>(NeeStrategy(), settings, lightMode, forced, regularize);
    case Kind::Mis:
        return std::make_shared<PathIntegrator<MisStrategy>>(MisStrategy(mis), settings, lightMode, forced, regularize);
    case Kind::Mixture:
        return std::make_shared<PathIntegrator<MixtureStrategy>>(MixtureStrategy(), settings, lightMode, forced, regularize);
    }
    return nullptr;
}

}  // namespace

IntegratorPtr createPathMatsIntegrator(const Props &p, LoadContext &) { return create(Kind::Mats, p); }
IntegratorPtr createPathNeeIntegrator(const Props &p, LoadContext &) { return create(Kind::Nee, p); }
IntegratorPtr createPathMisIntegrator(const Props &p, LoadContext &) { return create(Kind::Mis, p); }
IntegratorPtr createPathMixtureIntegrator(const Props &p, LoadContext &) { return create(Kind::Mixture, p); }

}  // namespace musa
