// Triangle meshes (OBJ files and single "triangle" surfaces), stored in world space
// and intersected by Embree's native triangle geometry.
#pragma once
#include <string>
#include "core/distribution.h"
#include "shapes/shape.h"

namespace musa {

struct MeshData {
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;  ///< per vertex, or empty
    std::vector<Vec2f> uvs;      ///< per vertex, or empty
    std::vector<uint32_t> indices;  ///< 3 per triangle
};

class TriangleMesh final : public Shape {
public:
    /// Takes local-space data and bakes `toWorld` in. Degenerate triangles are dropped
    /// (their per-triangle entries in `faceMaterial`, if given and not empty, too). Area
    /// sampling needs setSamplingWeights() first (Scene::build does it for emitters only:
    /// the distribution costs 12 bytes per triangle).
    TriangleMesh(MeshData data, const Transform &toWorld, std::vector<uint32_t> *faceMaterial = nullptr);

    unsigned attach(RTCDevice device, RTCScene scene) const override;
    void fillHit(const Ray &ray, unsigned primId, float u, float v, float t, SurfaceHit &h) const override;
    Bounds3 bounds() const override;
    size_t primitiveCount() const override { return d_.indices.size() / 3; }
    float area(unsigned primId) const override;
    const MeshData &data() const { return d_; }

    float sampleArea(Vec2f u, float uc, SurfaceHit &pt) const override;
    float pdfArea(const SurfaceHit &pt) const override;
    void setSamplingWeights(const std::vector<float> &emissive) override;
    float sampledArea() const override { return sampledArea_; }

private:
    MeshData d_;
    std::vector<Vec3f> tangents_;  // per-vertex dp/du directions (meshes with UVs and normals)
    Distribution1D triangles_;     // area-weighted choice among sampled triangles
    float sampledArea_ = 0;
};

}  // namespace musa
