// Ambient occlusion: the fraction of the cosine-weighted hemisphere above a hit that
// is unoccluded within `distance` (white = fully open). Misses see the background.
#include "core/warp.h"
#include "integrators/factories.h"
#include "scene/scene.h"

namespace musa {

namespace {
class AOIntegrator final : public Integrator {
public:
    std::unique_ptr<const Integrator> prepare(const Scene &) const override { return std::make_unique<AOIntegrator>(*this); }
    explicit AOIntegrator(float distance) : distance_(distance) {}
    Color3 Li(const Scene &scene, Sampler &sampler, const Ray &ray) const override {
        SurfaceHit h;
        if (!scene.intersect(ray, h)) return scene.backgroundRadiance(ray.d);
        Frame f(faceForward(h.ns, h.toViewer));
        Vec3f d = f.toWorld(warp::squareToCosineHemisphere(sampler.next2D()));
        Ray shadow = spawnRay(h, d);
        shadow.tmax = distance_;
        return scene.occluded(shadow) ? Color3(0) : Color3(1);
    }

private:
    float distance_;
};
}  // namespace

IntegratorPtr createAOIntegrator(const Props &p, LoadContext &) {
    return std::make_shared<AOIntegrator>(p.getPositive({"distance", "max_distance"}, INFINITY));
}

}  // namespace musa
