// A loaded scene, ready to render: camera, sampler, integrator, shapes and the
// Embree structure over them.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "render/camera.h"
#include "render/sampler.h"
#include "shapes/embree_scene.h"
#include "shapes/shape.h"

namespace musa {

class Integrator;

class Scene {
public:
    Camera camera;
    std::unique_ptr<Sampler> sampler;
    std::shared_ptr<Integrator> integrator;
    Color3 background{0};
    std::vector<ShapePtr> shapes;
    std::vector<std::string> warnings;

    /// Builds the acceleration structure; call after shapes are final.
    void build() { accel_.build(shapes); }

    /// Nearest hit; on success also sets up the shading frame (around ns, following dpdu).
    bool intersect(const Ray &ray, SurfaceHit &hit) const {
        if (!accel_.intersect(ray, hit)) return false;
        hit.shading = Frame(hit.ns, hit.dpdu);
        return true;
    }
    bool occluded(const Ray &ray) const { return accel_.occluded(ray); }
    /// Radiance arriving along a ray that leaves the scene in direction `dir`.
    Color3 backgroundRadiance(const Vec3f &) const { return background; }
    Bounds3 bounds() const {
        Bounds3 b;
        for (auto &s : shapes) b.expand(s->bounds());
        return b;
    }

private:
    EmbreeScene accel_;
};

}  // namespace musa
