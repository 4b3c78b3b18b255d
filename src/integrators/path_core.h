// What one path of the path tracers carries from vertex to vertex (PathState), and the
// steps both bounce loops take with it: the one-path loop (integrators/path.cpp) and the
// batched loop (integrators/batched_path.h). Each step is the same code in both, so the
// two loops differ only in when rays are traced: at once, or for many paths together.
//
// Random numbers are drawn in a fixed order at every vertex: the light sample's, then the
// scattering sample's, then Russian roulette's. A shadow ray is the last thing a light
// sample asks, so the batched loop may trace it later without changing any draw.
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
#pragma once
#include <algorithm>
#include <cmath>
#include <optional>
#include "integrators/factories.h"
#include "integrators/forced_inscatter.h"
#include "integrators/path_strategies.h"

namespace musa {

/// One path's state between events.
struct PathState {
    Color3 L{0}, beta{1};
    Ray ray;
    bool specular = true;  // the camera ray counts as specular: nothing sampled it
    float prevPdf = 0;
    LightContext prev{Vec3f(0)};  // the last vertex, which the lights were chosen for
    const Medium *medium = nullptr;
    int depth = 0;        // surface bounces so far
    int mediumDepth = 0;  // scattering events in media so far
    bool nonSpecularBefore = false;  // a diffuse or glossy bounce, or a medium scattering event, so far
    // With forced in-scattering, a real scattering vertex in a segment that had the
    // forced light sample skips its own light sample, and emission its phase sample
    // finds directly is not counted: both belong to the forced estimate.
    bool directFromScatterCovered = false;

    void start(const Ray &cameraRay, const Medium *cameraMedium) {
        *this = PathState();
        ray = cameraRay;
        prev = LightContext(ray.o);
        medium = cameraMedium;
    }
};

/// The steps of a path tracer finding light by `Strategy`, with forced in-scattering in
/// homogeneous media if `forced` is set.
template <class Strategy>
class PathCore {
public:
    PathCore(Strategy strategy, PathSettings settings, std::optional<ForcedInScatter> forced, bool regularize)
        : strategy_(std::move(strategy)), settings_(settings), forced_(std::move(forced)), regularize_(regularize) {}

    /// Builds the light tables for `scene` (Integrator::prepare).
    void prepare(const Scene &scene, LightSampler::Mode mode) {
        strategy_.prepare(scene, mode);
        if (forced_) forced_->prepare(scene, mode);
    }
    const Strategy &strategy() const { return strategy_; }

    /// A guard against endless walks (e.g. lossless unbounded haze): the most events a
    /// path may have.
    static constexpr int kMaxEvents = 1 << 22;

    /// What follows tracing s.ray (`hit`: whether it found a surface, then `h` as
    /// Scene::intersect fills it): free flight through the current medium, which may
    /// scatter in it; else the background if the ray escaped, a pass-through crossing, or a
    /// vertex on the surface. Light found is added to s.L, but light samples' shadow rays
    /// where shadows stop at the first surface go to `shadow` (light_sampling.h). False ends
    /// the path; true leaves s.ray the next ray to trace.
    template <class Shadow>
    bool event(const Scene &scene, Sampler &sampler, PathState &s, bool hit, SurfaceHit &h, Shadow &&shadow) const {
        // Free flight through the current medium: scatter inside it, or reach the hit.
        // (closed forms: homogeneous media only)
        if (const Medium *medium = s.medium) {
            const bool forcedSegment =
                forced_ && medium->homogeneous() && s.mediumDepth < settings_.maxMediumBounces;
            if (forcedSegment)
                s.L += s.beta * forced_->estimate(scene, strategy_.lights(), sampler, s.ray, hit ? h.t : INFINITY, medium);
            // The draws in a fixed order (as arguments, their order would be the
            // compiler's): the distance's, then the channel's.
            const float uDistance = sampler.next1D(), uChannel = sampler.next1D();
            MediumSample ms = medium->sample(s.ray, hit ? h.t : INFINITY, uChannel, uDistance);
            s.beta *= ms.weight;
            if (s.beta.isBlack()) return false;
            if (ms.scattered) return scatterInMedium(scene, sampler, s, s.ray(ms.t), forcedSegment, shadow);
        }
        if (!hit) {
            escaped(scene, s);
            return false;
        }
        const Material &m = *h.material;
        if (m.isInterface()) {  // a medium boundary or transparent surface: pass straight through
            s.beta *= m.transparency(h);
            if (s.beta.isBlack()) return false;
            s.medium = scene.mediumAfter(h, s.ray.d, s.medium);
            // From just past the crossing, so the next medium segment is measured from the
            // boundary.
            s.ray = continueRay(h, s.ray.d);
            return true;
        }
        return surface(scene, sampler, s, h, shadow);
    }

private:
    /// The ray left the scene: the infinite lights it sees.
    void escaped(const Scene &scene, PathState &s) const {
        if (s.directFromScatterCovered) return;
        for (const Light *l : scene.infiniteLights()) {
            float lightPdf = 0;
            Color3 Le = l->LeAndPdf(s.ray.d, s.prev, strategy_.weighsEmission(s.specular) ? &lightPdf : nullptr);
            if (!Le.isBlack()) s.L += s.beta * Le * strategy_.emissionWeight(s.specular, s.prevPdf, s.prev, l, lightPdf);
        }
    }

    /// A real scattering event at p in the current medium.
    template <class Shadow>
    bool scatterInMedium(const Scene &scene, Sampler &sampler, PathState &s, const Vec3f &p, bool forcedSegment,
                         Shadow &shadow) const {
        if (s.mediumDepth >= settings_.maxMediumBounces) return false;
        const MediumVertex v(context(p), -s.ray.d, s.medium);
        if (Strategy::kSamplesLights && !forcedSegment) s.L += s.beta * strategy_.direct(scene, sampler, v, shadow);
        ScatterSample next;
        if (!strategy_.scatter(scene, sampler, v, next)) return false;
        s.beta *= next.weight;
        s.prevPdf = next.pdf;
        s.directFromScatterCovered = forcedSegment;
        s.specular = false;
        s.nonSpecularBefore = true;
        s.prev = v.context();
        ++s.mediumDepth;
        if (!mediumRoulette(s.mediumDepth, s.beta, sampler)) return false;
        s.ray = v.probe(next.wi);
        return true;
    }

    /// A surface that is not pass-through: its emission, a light sample, the next
    /// direction and Russian roulette.
    template <class Shadow>
    bool surface(const Scene &scene, Sampler &sampler, PathState &s, SurfaceHit &h, Shadow &shadow) const {
        const Material &m = *h.material;
        faceViewer(m, h);
        Vec3f wo = h.shading.toLocal(h.toViewer);
        h.regularize = regularize_ && s.nonSpecularBefore;

        if (m.isEmissive() && !s.directFromScatterCovered) {
            Color3 Le = m.emitted(h, wo);
            const Light *light = scene.areaLight(h.shape);
            if (!Le.isBlack()) {
                float lightPdf =
                    strategy_.weighsEmission(s.specular) && light ? light->pdf(s.prev, normalize(s.ray.d), &h) : 0;
                s.L += s.beta * Le * strategy_.emissionWeight(s.specular, s.prevPdf, s.prev, light, lightPdf);
            }
        }
        s.directFromScatterCovered = false;
        if (s.depth >= settings_.maxBounces) return false;

        const SurfaceVertex v(h, m, wo, context(h.p, h.ng), scene.mediumAfter(h, h.toViewer, s.medium));
        if (Strategy::kSamplesLights && !v.deltaOnly()) s.L += s.beta * strategy_.direct(scene, sampler, v, shadow);
        ScatterSample next;
        if (!strategy_.scatter(scene, sampler, v, next)) return false;
        s.beta *= next.weight;
        s.specular = next.delta;
        s.nonSpecularBefore = s.nonSpecularBefore || !next.delta;
        s.prevPdf = next.pdf;
        if (s.beta.isBlack()) return false;
        s.prev = v.context();
        s.medium = scene.mediumAfter(h, next.wi, s.medium);
        ++s.depth;
        if (!russianRoulette(s.depth, s.beta, sampler)) return false;
        s.ray = v.probe(next.wi);
        return true;
    }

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

    Strategy strategy_;
    PathSettings settings_;
    std::optional<ForcedInScatter> forced_;
    bool regularize_;
};

}  // namespace musa
