// Shows |shading normal| as a colour; black where the ray escapes.
#include "integrators/factories.h"
#include "scene/scene.h"

namespace musa {

namespace {
class NormalsIntegrator final : public Integrator {
public:
    std::unique_ptr<const Integrator> prepare(const Scene &) const override { return std::make_unique<NormalsIntegrator>(*this); }
    Color3 Li(const Scene &scene, Sampler &, const Ray &ray) const override {
        SurfaceHit h;
        if (!scene.intersect(ray, h)) return Color3(0);
        Vec3f n = abs(h.ns);
        return {n.x, n.y, n.z};
    }
};
}  // namespace

IntegratorPtr createNormalsIntegrator(const Props &, LoadContext &) { return std::make_shared<NormalsIntegrator>(); }

}  // namespace musa
