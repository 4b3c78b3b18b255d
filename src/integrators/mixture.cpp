#include "integrators/mixture.h"

namespace musa {

void MixtureStrategy::prepare(const Scene &scene, LightSampler::Mode mode) {
    std::vector<LightPtr> found;
    deltaLights_.clear();
    for (const LightPtr &l : scene.lights) {
        if (l->isDelta()) deltaLights_.push_back(l.get());
        else found.push_back(l);
    }
    lights_ = LightSampler(found, mode == LightSampler::Mode::All ? LightSampler::Mode::Power : mode);
    std::vector<ShapePtr> emitters;
    for (const ShapePtr &s : scene.shapes)
        if (scene.areaLight(s.get())) emitters.push_back(s);
    emitters_ = std::make_shared<EmbreeScene>();
    emitters_->build(emitters);
}

float MixtureStrategy::lightDirectionPdf(const Scene &scene, const LightContext &at, const Vec3f &wi, Ray probe) const {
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

}  // namespace musa
