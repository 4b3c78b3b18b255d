// The path tracers: one bounce loop (PathIntegrator below), templated on the strategy that
// finds light (integrators/path_strategies.h: mats, nee, mis; integrators/mixture.h:
// darts' mixture), so each strategy's choices cost no branch on the hot path.
// Infinite lights (environment map, colour background) are lights like the others.
// max_bounces as in darts: 1 = direct lighting only. Russian roulette from rr_depth.
// light_sampler picks one light per light sample (by power, or uniformly) or takes all of
// them. "regularize" (pbrt-v4's path regularisation) widens near-specular microfacet lobes
// after the first non-specular bounce.
// The bounce itself, shared with the batched loop (integrators/batched_path.h), is in
// integrators/path_core.h, media included.
#include <cmath>
#include <optional>
#include "integrators/batched_path.h"
#include "integrators/factories.h"
#include "integrators/forced_inscatter.h"
#include "integrators/mixture.h"
#include "integrators/path_core.h"

namespace musa {

namespace {

template <class Strategy>
class PathIntegrator final : public Integrator {
public:
    PathIntegrator(Strategy strategy, PathSettings settings, LightSampler::Mode lightMode,
                   std::optional<ForcedInScatter> forced, bool regularize)
        : core_(std::move(strategy), settings, std::move(forced), regularize), lightMode_(lightMode) {}

    bool samplesLights() const override { return Strategy::kSamplesLights; }
    std::unique_ptr<const Integrator> prepare(const Scene &scene) const override {
        auto ready = std::make_unique<PathIntegrator>(*this);
        ready->core_.prepare(scene, lightMode_);
        return ready;
    }

    std::string batchRefusal(const Scene &) const override { return ""; }
    std::unique_ptr<BatchWorkspace> newBatchWorkspace(const Sampler &prototype) const override {
        return BatchedPath<Strategy>::workspace(prototype);
    }
    void renderBatch(const Scene &scene, CameraSampleQueue &queue, BatchWorkspace &workspace) const override {
        BatchedPath<Strategy>::render(scene, core_, queue, workspace);
    }

    Color3 Li(const Scene &scene, Sampler &sampler, const Ray &cameraRay) const override {
        PathState s;
        s.start(cameraRay, scene.cameraMedium);
        // One record for the whole path, not one per vertex: zeroing ~160 bytes per vertex
        // showed as 2% of a Cornell box's time. Every hit writes every field of it
        // (tested: Scene.EveryHitWritesTheWholeRecord).
        SurfaceHit h;
        for (int events = 0; events < PathCore<Strategy>::kMaxEvents; ++events) {
            bool hit = scene.intersect(s.ray, h);
            if (!core_.event(scene, sampler, s, hit, h, ShadowNow{scene})) break;
        }
        return s.L;
    }

private:
    PathCore<Strategy> core_;
    LightSampler::Mode lightMode_;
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
