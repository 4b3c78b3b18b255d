// Shapes: geometry that Embree intersects and that reports the differential
// geometry of a hit.
#pragma once
#include <embree3/rtcore.h>
#include <algorithm>
#include <memory>
#include <vector>
#include "core/bounds.h"
#include "core/direction_cone.h"
#include "core/interaction.h"
#include "core/transform.h"
#include "core/vertex_attributes.h"
#include "core/light_context.h"
#include "materials/material.h"
#include "media/medium.h"

namespace musa {

class Shape {
public:
    virtual ~Shape() = default;
    /// Creates the Embree geometry, attaches it to `scene` and returns its geometry id.
    virtual unsigned attach(RTCDevice device, RTCScene scene) const = 0;
    /// Fills position, normals, UV, tangents and the shading frame (around ns, following
    /// dpdu) for a hit found by Embree.
    virtual void fillHit(const Ray &ray, unsigned primId, float u, float v, float t, SurfaceHit &h) const = 0;
    virtual Bounds3 bounds() const = 0;
    /// A cone holding the shading normals of the whole surface (the sides it emits from, for
    /// the BVH light sampler); every direction unless a shape knows better.
    virtual DirectionCone normalCone() const { return DirectionCone::all(); }
    virtual size_t primitiveCount() const { return 1; }
    /// Surface area of one primitive (world space).
    virtual float area(unsigned primId) const = 0;
    /// What the surface gives at its vertices beyond the hit record (a PLY mesh's colours),
    /// for the hits on it; null when nothing.
    virtual const VertexAttributes *vertexAttributes() const { return nullptr; }

    // Sampling, for shapes that emit light. Points come back with p, ng, ns, uv, dpdu,
    // dpdv, primId and the shading frame set.

    /// Uniform point on the surface (per unit area, over the primitives chosen by
    /// setSamplingWeights); returns the area density, 0 on failure.
    virtual float sampleArea(Vec2f u, float uc, SurfaceHit &pt) const = 0;
    /// Area density of sampleArea() at a point of primitive pt.primId.
    virtual float pdfArea(const SurfaceHit &pt) const = 0;
    /// A point as seen from `at` (its point, and on a surface its normal); returns the
    /// solid-angle density at at.p (0 on failure). Default: area sampling converted by
    /// distance^2 / |cos|; shapes may do better.
    virtual float sampleToward(const LightContext &at, Vec2f u, float uc, SurfaceHit &pt) const;
    /// Solid-angle density with which sampleToward(at) yields pt.
    virtual float pdfToward(const LightContext &at, const SurfaceHit &pt) const;
    /// Restricts and weights area sampling per primitive (meshes: only emissive
    /// triangles; an empty list means all); default weights are the areas.
    virtual void setSamplingWeights(const std::vector<float> &) {}

    const Material *material(unsigned primId) const {
        return perPrimitive_.empty() ? material_.get() : materials_[perPrimitive_[primId]].get();
    }
    void setMaterial(MaterialPtr m) { material_ = std::move(m); }
    /// Per-primitive materials (meshes with usemtl): index into `list` per primitive.
    void setMaterials(std::vector<MaterialPtr> list, std::vector<uint32_t> perPrimitive) {
        materials_ = std::move(list);
        perPrimitive_ = std::move(perPrimitive);
    }
    /// Every distinct material the shape uses.
    std::vector<const Material *> materials() const {
        std::vector<const Material *> r;
        if (perPrimitive_.empty()) r.push_back(material_.get());
        for (auto &m : materials_) r.push_back(m.get());
        return r;
    }

    const MediumInterface &mediumInterface() const { return media_; }
    void setMediumInterface(const MediumInterface &mi) { media_ = mi; }

    /// Total sampled area.
    virtual float sampledArea() const { return area(0); }

private:
    MediumInterface media_;
    MaterialPtr material_;
    std::vector<MaterialPtr> materials_;
    std::vector<uint32_t> perPrimitive_;
};

using ShapePtr = std::shared_ptr<const Shape>;
/// A shape while it is being built (its material, media and emission still to be set).
using ShapeBuildPtr = std::shared_ptr<Shape>;

/// An area density at pt converted to solid angle seen from ref: pdfA d^2 / cos. 0 where
/// pt is ref or seen edge-on.
float areaToSolidAngle(float pdfA, const Vec3f &ref, const SurfaceHit &pt);

/// For sampling a light's solid angle from a point on a surface (pbrt-v4's warp): the
/// |cosine| between the surface normal and the direction to a corner p of the light, at
/// least 0.01. A bilinear warp of the sampling's uniforms by these weights at the corners
/// of the square that map to the light's corners makes the samples follow the receiver's
/// cosine roughly. (LightContext::n is 0 in a medium: callers check onSurface first.)
inline bool onSurface(const LightContext &at) { return at.n.x != 0 || at.n.y != 0 || at.n.z != 0; }
inline float receiverCosine(const LightContext &at, const Vec3f &p) {
    return std::max(0.01f, absDot(at.n, normalize(p - at.p)));
}

/// Sphere of `radius` at the local origin, placed by an arbitrary affine transform
/// (non-uniform scale gives an ellipsoid). UV: u = (atan2(-z, x) + pi) / (2 pi),
/// v = acos(-y / r) / pi (v = 0 at the bottom pole).
/// A sphere of `radius` at the local origin. Traced as user geometry, intersected in double
/// precision in its local space; or, if `embree` and toWorld is a similarity, as Embree's own
/// point sphere (RTC_GEOMETRY_TYPE_SPHERE_POINT: single precision, traced by Embree's vector
/// kernels).
ShapeBuildPtr makeSphere(float radius, const Transform &toWorld, bool embree = false);
/// Rectangle spanning +-size/2 in local x and y at z = 0, normal +z; UV (0,0) at (-x,-y).
ShapeBuildPtr makeQuad(Vec2f size, const Transform &toWorld);
/// Disk of `radius` at the local origin in z = 0, normal +z; UV u = phi / (2 pi),
/// v = 1 - r / radius (pbrt-v4's).
ShapeBuildPtr makeDisk(float radius, const Transform &toWorld);

}  // namespace musa
