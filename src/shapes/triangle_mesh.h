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

/// Area sampling among a mesh's triangles (those setWeights' mask keeps), in proportion to
/// their areas: for TriangleMesh and its placed copies (InstancedMesh), whose area() and
/// fillHit() give world-space values. A triangle drawn with probability area / total and
/// then uniformly over its area has density 1 / total on every kept triangle, so neither
/// sampling nor pdf() needs the triangle's area.
class TriangleAreaSampler {
public:
    template <class Mesh>
    void setWeights(const Mesh &mesh, const std::vector<float> &mask) {
        std::vector<float> w(mesh.primitiveCount());
        for (size_t i = 0; i < w.size(); ++i) w[i] = mask.empty() || mask[i] > 0 ? mesh.area(unsigned(i)) : 0;
        triangles_ = Distribution1D(w);
        double total = triangles_.sum();
        total_ = float(total);
        invTotal_ = total > 0 ? float(1 / total) : 0;
    }
    template <class Mesh>
    float sample(const Mesh &mesh, Vec2f u, float uc, SurfaceHit &pt) const {
        if (!(total_ > 0)) return 0;
        size_t prim = triangles_.sampleDiscrete(uc);
        Vec2f b = squareToTriangle(u);
        mesh.fillHit(Ray(), unsigned(prim), b.x, b.y, 0, pt);
        pt.primId = unsigned(prim);
        pt.shading = Frame(pt.ns, pt.dpdu);
        return invTotal_;
    }
    float pdf(const SurfaceHit &pt) const { return triangles_.pmf(pt.primId) > 0 ? invTotal_ : 0; }
    float total() const { return total_; }

private:
    static Vec2f squareToTriangle(Vec2f u);  // warp::squareToUniformTriangle
    Distribution1D triangles_;
    float total_ = 0, invTotal_ = 0;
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

    /// fillHit and area of a copy of this mesh placed by `toWorld` (an InstancedMesh): the
    /// values a mesh built with that transform would give, up to rounding.
    void fillHitPlaced(const Transform &toWorld, unsigned primId, float u, float v, SurfaceHit &h) const;
    float areaPlaced(const Transform &toWorld, unsigned primId) const;

    float sampleArea(Vec2f u, float uc, SurfaceHit &pt) const override { return sampler_.sample(*this, u, uc, pt); }
    float pdfArea(const SurfaceHit &pt) const override { return sampler_.pdf(pt); }
    void setSamplingWeights(const std::vector<float> &emissive) override { sampler_.setWeights(*this, emissive); }
    float sampledArea() const override { return sampler_.total(); }

private:
    template <class Space>
    void fillHitIn(const Space &space, unsigned primId, float u, float v, SurfaceHit &h) const;

    MeshData d_;
    std::vector<Vec3f> tangents_;  // per-vertex dp/du directions (meshes with UVs and normals)
    TriangleAreaSampler sampler_;
};

}  // namespace musa
