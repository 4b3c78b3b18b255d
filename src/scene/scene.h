// A loaded scene, ready to render: camera, sampler, shapes, lights, media and the Embree
// structure over them. The integrator that renders it is not part of it (the loader gives
// the one the scene file asks for beside it: loader/loader.h).
#pragma once
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>
#include "lights/light.h"
#include "materials/material.h"
#include "cameras/camera.h"
#include "samplers/sampler.h"
#include "shapes/embree_scene.h"
#include "shapes/shape.h"

namespace musa {

class Scene {
public:
    Camera camera;
    std::unique_ptr<Sampler> sampler;
    Color3 background{0};        ///< colour background (used when there is no environment map)
    LightPtr environment;        ///< environment map, if any
    std::vector<ShapePtr> shapes;  ///< set by build()
    std::vector<std::string> warnings;
    /// The files the scene file names or reads through them (meshes, material libraries,
    /// textures, maps, volumes), as resolved paths.
    std::vector<std::string> files;
    std::vector<MediumPtr> media;          ///< owns every medium the shapes refer to
    const Medium *cameraMedium = nullptr;  ///< the medium the camera is in
    bool hasMedia() const { return !media.empty(); }
    /// Whether shadow rays must walk through surfaces (media, or pass-through surfaces
    /// such as `transparent`) rather than stop at the first: then transmittance().
    bool shadowsCrossSurfaces() const { return hasMedia() || passThrough_; }

    /// The medium a ray is in after crossing surface `h` in direction `d` (unchanged if
    /// the surface separates no media).
    const Medium *mediumAfter(const SurfaceHit &h, const Vec3f &d, const Medium *current) const {
        const MediumInterface &mi = h.shape->mediumInterface();
        if (!mi.set) return current;
        return dot(d, h.ng) < 0 ? mi.inside : mi.outside;
    }
    /// Transmittance along a shadow ray in medium `m`: through pass-through surfaces
    /// (medium interfaces, transparent), blocked (0) by any other surface.
    Color3 transmittance(Ray ray, const Medium *m) const;
    /// The first surface along the ray that is not a medium interface, and the
    /// transmittance up to it (or to infinity: false when the ray leaves the scene).
    bool intersectThroughInterfaces(Ray ray, const Medium *m, SurfaceHit &hit, Color3 &Tr) const;
    /// The medium at point p, found from the first medium boundary a ray from p meets.
    const Medium *mediumAt(const Vec3f &p, const Medium *fallback) const;

    /// Lights that are not shapes (point, spot, sun), from the scene file.
    std::vector<LightPtr> extraLights;
    /// Every light: emissive shapes, extra lights, then the environment or colour background.
    std::vector<LightPtr> lights;

    /// The BVH layout build() asks for (the scene's "accelerator": {"compact": ...}).
    EmbreeScene::Layout bvhLayout = EmbreeScene::Layout::Auto;
    /// Embree's robust traversal (the accelerator's "robust", true).
    bool robustTraversal = true;

    /// Takes the shapes, still mutable while emitting ones set up their sampling over their
    /// emitting primitives, then keeps them const in `shapes` and builds the acceleration
    /// structure and the lights. Call once the shapes are final; a second call rebuilds.
    void build(std::vector<ShapeBuildPtr> shapes);
    /// The area light of an emissive shape, or nullptr.
    const Light *areaLight(const Shape *s) const {
        auto it = shapeLights_.find(s);
        return it == shapeLights_.end() ? nullptr : it->second;
    }
    const std::vector<const Light *> &infiniteLights() const { return infinite_; }

    /// Nearest hit; on success the shape's shading frame, as the material adjusts it
    /// (normal and bump maps).
    bool intersect(const Ray &ray, SurfaceHit &hit) const {
        if (!accel_.intersect(ray, hit)) return false;
        if (hit.material) hit.material->adjustShading(hit);
        return true;
    }
    bool occluded(const Ray &ray) const { return accel_.occluded(ray); }
    /// The same two queries for n rays at once, in Embree's packets (EmbreeScene).
    void intersect(const Ray *rays, size_t n, SurfaceHit *hits, uint8_t *found, bool coherent) const {
        accel_.intersect(rays, n, hits, found, coherent);
        for (size_t k = 0; k < n; ++k)
            if (found[k] && hits[k].material) hits[k].material->adjustShading(hits[k]);
    }
    void occluded(const Ray *rays, size_t n, uint8_t *blocked) const { accel_.occluded(rays, n, blocked); }
    const EmbreeScene &accelerator() const { return accel_; }
    /// Radiance arriving along a ray that leaves the scene in direction `dir`.
    Color3 backgroundRadiance(const Vec3f &dir) const {
        Color3 L(0);
        for (const Light *l : infinite_) L += l->Le(dir);
        return L;
    }
    Bounds3 bounds() const {
        Bounds3 b;
        for (auto &s : shapes) b.expand(s->bounds());
        return b;
    }

private:
    /// Walks the pass-through shapes along the ray (up to ray.tmax), multiplying Tr by the
    /// media between crossings and the surfaces' transparencies. True when it stops at a
    /// face that is not pass-through (a pass-through shape's opaque face, in hit); false at
    /// the end of the ray, or when Tr became black.
    bool walkPassThrough(Ray ray, const Medium *m, SurfaceHit &hit, Color3 &Tr) const;

    EmbreeScene accel_;
    std::unordered_map<const Shape *, const Light *> shapeLights_;
    std::vector<const Light *> infinite_;
    bool passThrough_ = false;  // some surface is pass-through (see shadowsCrossSurfaces)
};

}  // namespace musa
