#include "scene/scene.h"
#include "materials/material.h"

namespace musa {

void Scene::build() {
    accel_.build(shapes);
    lights.clear();
    shapeLights_.clear();
    infinite_.clear();
    for (const auto &s : shapes) {
        std::vector<float> emissive(s->primitiveCount(), 0.0f);
        bool any = false;
        for (size_t i = 0; i < emissive.size(); ++i) {
            const Material *m = s->material(unsigned(i));
            if (m && m->isEmissive()) {
                emissive[i] = 1;
                any = true;
            }
        }
        if (!any) continue;
        const_cast<Shape &>(*s).setSamplingWeights(emissive);
        lights.push_back(makeAreaLight(s.get()));
        shapeLights_[s.get()] = lights.back().get();
    }
    Bounds3 b = bounds();
    Vec3f c = b.valid() ? (b.lo + b.hi) * 0.5f : Vec3f(0);
    float r = b.valid() ? std::max(1e-3f, length(b.hi - b.lo) * 0.5f) : 1.0f;
    std::vector<LightPtr> others = extraLights;
    LightPtr sky = environment;
    if (!sky && !background.isBlack()) sky = makeConstantInfiniteLight(background);
    if (sky) others.push_back(sky);
    for (auto &l : others) {
        l->preprocess(c, r);
        lights.push_back(l);
        if (l->isInfinite()) infinite_.push_back(l.get());
    }
}

}  // namespace musa
