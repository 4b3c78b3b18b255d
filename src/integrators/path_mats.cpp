// Path tracing with BSDF (material) sampling only: emission is counted where a path
// happens to hit it. max_bounces as in darts: 1 = direct light only.
// Russian roulette starts after rr_depth bounces.
#include "integrators/factories.h"
#include "materials/material.h"
#include "scene/scene.h"

namespace musa {

namespace {
class PathMatsIntegrator final : public Integrator {
public:
    explicit PathMatsIntegrator(PathSettings s) : maxBounces_(s.maxBounces), rrDepth_(s.rrDepth) {}

    Color3 Li(const Scene &scene, Sampler &sampler, const Ray &cameraRay) const override {
        Color3 L(0), beta(1);
        Ray ray = cameraRay;
        for (int depth = 0;; ++depth) {
            SurfaceHit h;
            if (!scene.intersect(ray, h)) {
                L += beta * scene.backgroundRadiance(ray.d);
                break;
            }
            const Material &m = *h.material;
            if (m.twoSided() && dot(h.toViewer, h.ns) < 0) h.shading = h.shading.flipped();
            Vec3f wo = h.shading.toLocal(h.toViewer);
            if (m.isEmissive()) L += beta * m.emitted(h, wo);
            if (depth >= maxBounces_) break;

            BSDFSample bs;
            Vec2f u = sampler.next2D();
            float uc = sampler.next1D();
            if (!m.sample(h, wo, u, uc, bs)) break;
            beta *= bs.weight;
            if (beta.isBlack()) break;

            // Russian roulette on the throughput.
            if (depth + 1 >= rrDepth_) {
                float q = std::min(0.95f, beta.maxComponent());
                if (sampler.next1D() >= q) break;
                beta *= 1 / q;
            }
            ray = spawnRay(h, h.shading.toWorld(bs.wi));
        }
        return L;
    }

private:
    int maxBounces_, rrDepth_;
};
}  // namespace

IntegratorPtr createPathMatsIntegrator(const Props &p, LoadContext &) {
    return std::make_shared<PathMatsIntegrator>(readPathSettings(p));
}

}  // namespace musa
