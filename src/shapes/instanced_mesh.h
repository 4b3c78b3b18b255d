// Copies of one mesh: the mesh is held once, in its own (object) space, with one Embree
// BVH per device, and each copy is an Embree instance of that BVH with its own transform,
// materials and media (pbrt-v4's object instances, Mitsuba 3's shapegroup and instance).
// The loader makes one for every use of an OBJ file that the scene uses more than once,
// so N copies cost the mesh's memory once plus about 100 bytes each (and, for the copies
// that emit light, their area sampling: see TriangleAreaSampler).
#pragma once
#include <mutex>
#include <utility>
#include "shapes/triangle_mesh.h"

namespace musa {

/// The shared part: the object-space mesh and its BVHs.
class MeshPrototype {
public:
    explicit MeshPrototype(std::shared_ptr<const TriangleMesh> mesh) : mesh_(std::move(mesh)) {}
    ~MeshPrototype();
    MeshPrototype(const MeshPrototype &) = delete;
    MeshPrototype &operator=(const MeshPrototype &) = delete;

    const TriangleMesh &mesh() const { return *mesh_; }
    /// The mesh's Embree scene on `device`, built on first use.
    RTCScene scene(RTCDevice device) const;

private:
    std::shared_ptr<const TriangleMesh> mesh_;
    mutable std::mutex lock_;
    mutable std::vector<std::pair<RTCDevice, RTCScene>> scenes_;
};

class InstancedMesh final : public Shape, public VertexAttributes {
public:
    InstancedMesh(std::shared_ptr<const MeshPrototype> prototype, const Transform &toWorld);

    unsigned attach(RTCDevice device, RTCScene scene) const override;
    void fillHit(const Ray &ray, unsigned primId, float u, float v, float t, SurfaceHit &h) const override;
    /// TriangleMesh::fillTriangle for this copy.
    void fillTriangle(unsigned tri, float b1, float b2, SurfaceHit &h) const {
        prototype_->mesh().fillTrianglePlaced(toWorld_, tri, b1, b2, h);
    }
    Vec3f pointError(unsigned tri, float b1, float b2, const Vec3f &p) const {
        return prototype_->mesh().pointErrorPlaced(toWorld_, tri, b1, b2, p);
    }
    void trianglePositions(unsigned tri, Vec3f p[3]) const {
        prototype_->mesh().trianglePositionsPlaced(toWorld_, tri, p);
    }
    Bounds3 bounds() const override { return bounds_; }
    size_t primitiveCount() const override { return prototype_->mesh().primitiveCount(); }
    float area(unsigned primId) const override { return prototype_->mesh().areaPlaced(toWorld_, primId); }
    bool flatShaded() const { return prototype_->mesh().flatShaded(); }
    const VertexAttributes *vertexAttributes() const override {
        return prototype_->mesh().vertexAttributes() ? this : nullptr;
    }
    Color3 vertexColor(const SurfaceHit &h) const override {
        Vec3f p[3];
        Color3 c[3];
        trianglePositions(h.primId, p);
        prototype_->mesh().triangleColors(h.primId, c);
        return interpolateOnTriangle(p, c, h.p);
    }

    float sampleArea(Vec2f u, float uc, SurfaceHit &pt) const override { return sampler_.sample(*this, u, uc, pt); }
    float pdfArea(const SurfaceHit &pt) const override { return sampler_.pdf(pt); }
    float sampleToward(const LightContext &at, Vec2f u, float uc, SurfaceHit &pt) const override {
        return sampler_.sampleToward(*this, at, u, uc, pt);
    }
    float pdfToward(const LightContext &at, const SurfaceHit &pt) const override { return sampler_.pdfToward(*this, at, pt); }
    void setSamplingWeights(const std::vector<float> &emissive) override { sampler_.setWeights(*this, emissive); }
    float sampledArea() const override { return sampler_.total(); }
    const MeshPrototype &prototype() const { return *prototype_; }

private:
    std::shared_ptr<const MeshPrototype> prototype_;
    Transform toWorld_;
    Bounds3 bounds_;
    TriangleAreaSampler sampler_;  // (filled for emitters only)
};

}  // namespace musa
