#include "scene/scene.h"
#include "materials/material.h"

namespace musa {

void Scene::build(std::vector<ShapeBuildPtr> built) {
    for (const auto &s : built) {
        // A per-primitive emission mask only for shapes that emit at all (a mask for every
        // triangle of a big mesh would be wasted memory).
        bool any = false;
        for (const Material *m : s->materials()) any = any || (m && m->isEmissive());
        if (!any) continue;
        std::vector<float> emissive(s->primitiveCount(), 0.0f);
        for (size_t i = 0; i < emissive.size(); ++i) {
            const Material *m = s->material(unsigned(i));
            emissive[i] = m && m->isEmissive() ? 1.0f : 0.0f;
        }
        s->setSamplingWeights(emissive);
    }
    shapes.assign(built.begin(), built.end());
    accel_.build(shapes, bvhLayout, robustTraversal);
    lights.clear();
    shapeLights_.clear();
    infinite_.clear();
    passThrough_ = false;
    for (const auto &s : shapes)
        for (const Material *m : s->materials()) passThrough_ = passThrough_ || (m && m->isInterface());
    for (const auto &s : shapes) {
        bool any = false;
        for (const Material *m : s->materials()) any = any || (m && m->isEmissive());
        if (!any) continue;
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

namespace musa {

bool Scene::walkPassThrough(Ray ray, const Medium *m, SurfaceHit &hit, Color3 &Tr) const {
    // Medium lengths are measured between actual crossing points, so the offsets that
    // keep rays off the surfaces they start on do not shorten them.
    Vec3f segmentStart = ray(ray.tmin);
    const bool bounded = !std::isinf(ray.tmax);
    const Vec3f end = ray(bounded ? ray.tmax : 0.0f), dir = normalize(ray.d);
    for (int i = 0; i < 256; ++i) {
        bool crossed = accel_.intersectPassThrough(ray, hit);
        if (m)
            Tr *= m->transmittance(segmentStart, dir, crossed ? length(hit.p - segmentStart)
                                                      : bounded ? length(end - segmentStart) : INFINITY);
        if (!crossed || Tr.isBlack()) return false;
        if (!hit.material || !hit.material->isInterface()) return true;
        Tr *= hit.material->transparency(hit);
        if (Tr.isBlack()) return false;
        m = mediumAfter(hit, ray.d, m);
        segmentStart = hit.p;
        // Continue beyond the crossing toward the same end point.
        Vec3f o = offsetRayOrigin(hit, ray.d);
        float tRest = bounded ? dot(end - o, ray.d) / lengthSquared(ray.d) : INFINITY;
        if (!(tRest > 0)) return false;  // the end lies within the offset
        ray = Ray(o, ray.d, 0, tRest);
    }
    Tr = Color3(0);
    return false;
}

Color3 Scene::transmittance(Ray ray, const Medium *m) const {
    // An opaque surface anywhere on the segment blocks it, whatever lies before it: one
    // any-hit query over the opaque shapes settles most shadow rays. The rest walk the
    // pass-through shapes alone (a scene of their own) for the media between crossings.
    if (accel_.occludedByOpaque(ray)) return Color3(0);
    Color3 Tr(1);
    SurfaceHit h;
    return walkPassThrough(ray, m, h, Tr) ? Color3(0) : Tr;
}

bool Scene::intersectThroughInterfaces(Ray ray, const Medium *m, SurfaceHit &hit, Color3 &Tr) const {
    // The nearest opaque surface in one query over the opaque shapes, then the
    // pass-through shapes up to it.
    Tr = Color3(1);
    SurfaceHit opaque;
    const bool blocked = accel_.intersectOpaque(ray, opaque);
    if (blocked) ray.tmax = opaque.t;
    if (!walkPassThrough(ray, m, hit, Tr)) {
        if (!blocked) return false;
        hit = opaque;
    }
    if (hit.material) hit.material->adjustShading(hit);  // the record intersect() gives
    return true;
}

const Medium *Scene::mediumAt(const Vec3f &p, const Medium *fallback) const {
    Ray ray(p, normalize(Vec3f(0.2113f, 0.9171f, 0.3380f)));
    for (int i = 0; i < 256; ++i) {
        SurfaceHit h;
        if (!accel_.intersect(ray, h)) return fallback;
        const MediumInterface &mi = h.shape->mediumInterface();
        if (mi.set) return dot(ray.d, h.ng) > 0 ? mi.inside : mi.outside;
        ray = Ray(offsetRayOrigin(h, ray.d), ray.d);
    }
    return fallback;
}

}  // namespace musa
