// Triangle meshes (OBJ files and single "triangle" surfaces), stored in world space
// and intersected by Embree's native geometry. Big meshes go to Embree as quads:
// triangles that share an edge are paired into a quad (Embree tests a quad v0 v1 v2 v3
// as the two triangles v0 v1 v3 and v2 v3 v1, so a pair is its two triangles exactly),
// and the others become quads whose last two vertices are one. Half the primitives make
// the build's references and the BVH about half the size; on small meshes Embree's
// triangles trace faster, so they stay triangles (see kPairAbove).
// Everything else (materials, areas, sampling, primId in hit records) counts triangles.
#pragma once
#include <algorithm>
#include <string>
#include "core/distribution.h"
#include "core/spherical_triangle.h"
#include "core/warp.h"
#include "shapes/shape.h"

namespace musa {

struct MeshData {
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;  ///< per vertex, or empty
    std::vector<Vec2f> uvs;      ///< per vertex, or empty
    std::vector<uint32_t> indices;  ///< 3 per triangle
    std::vector<Color3> colors;     ///< per vertex, or empty
    /// Per vertex, the direction of dp/du for shading frames (a glTF file's TANGENT), or
    /// empty: then found from the UVs. Used only with normals.
    std::vector<Vec3f> tangents;
};

/// The colour at `point` on a triangle with vertices p and vertex colours c: barycentric
/// interpolation of the point projected onto the triangle's plane (least squares in its
/// edges), clamped to the triangle so that a point rounded off it stays on it.
Color3 interpolateOnTriangle(const Vec3f p[3], const Color3 c[3], const Vec3f &point);

/// Area sampling among a mesh's triangles (those setWeights' mask keeps), in proportion to
/// their areas: for TriangleMesh and its placed copies (InstancedMesh), whose area() and
/// fillHit() give world-space values. A triangle drawn with probability area / total and
/// then uniformly over its area has density 1 / total on every kept triangle, so neither
/// sampling nor pdf() needs the triangle's area. The distribution holds the kept triangles
/// only (12 bytes each, plus their 4-byte index), so a big mesh with a few emitting faces
/// pays for those alone.
///
/// Seen from a point (sampleToward, for light sampling), the triangle is drawn the same way,
/// and the point in it by the solid angle it subtends (pbrt-v4's choice), which is uniform over what the point sees of it instead of crowding the
/// directions toward its far parts; from a point on a surface, warped to follow the
/// surface's cosine. The density is then the triangle's probability times the warp's over
/// its solid angle. Triangles that look small from the point, where the two nearly agree
/// and area sampling costs less, and those that subtend too little or too much
/// (SphericalTriangle::init), are sampled by area.
///
/// On a flat-shaded mesh (no vertex normals) a sampled point's record is the same all over
/// its triangle but for the position and uv, which are affine in the barycentrics. Up to
/// kMaxCached kept triangles then keep their record, made once by fillHit, and a sample
/// only places the point in it: no normal, tangents or shading frame to rebuild, each a
/// square root and a division long. The cached records equal what fillHit gives, bit for
/// bit (tested).
class TriangleAreaSampler {
public:
    static constexpr size_t kMaxCached = 16384;  // about 3.3 MB of records at most

    template <class Mesh>
    void setWeights(const Mesh &mesh, const std::vector<float> &mask) {
        std::vector<float> w;
        prims_.clear();
        cache_.clear();
        size_t n = mesh.primitiveCount();
        for (size_t i = 0; i < n; ++i) {
            float a = mask.empty() || mask[i] > 0 ? mesh.area(unsigned(i)) : 0;
            if (!(a > 0)) continue;
            prims_.push_back(uint32_t(i));
            w.push_back(a);
        }
        allKept_ = prims_.size() == n;
        triangles_ = Distribution1D(w);
        double total = triangles_.sum();
        total_ = float(total);
        invTotal_ = total > 0 ? float(1 / total) : 0;
        if (!mesh.flatShaded() || prims_.size() > kMaxCached) return;
        cache_.resize(prims_.size());
        for (size_t k = 0; k < prims_.size(); ++k) {
            FlatTriangle &f = cache_[k];
            const Vec2f corners[3] = {{0, 0}, {1, 0}, {0, 1}};
            for (int c = 0; c < 3; ++c) {  // exactly the vertices (and their uvs), placed
                SurfaceHit h;
                mesh.fillTriangle(prims_[k], corners[c].x, corners[c].y, h);
                f.p[c] = h.p;
                f.uv[c] = h.uv;
            }
            f.at = recordAt(mesh, prims_[k], {1.0f / 3, 1.0f / 3});
        }
    }
    template <class Mesh>
    float sample(const Mesh &mesh, Vec2f u, float uc, SurfaceHit &pt) const {
        if (!(total_ > 0)) return 0;
        size_t k = triangles_.sampleDiscrete(uc);
        placeAt(mesh, k, squareToTriangle(u), pt);
        return invTotal_;
    }
    /// A point as seen from at.p, and its solid-angle density (see the class comment).
    template <class Mesh>
    float sampleToward(const Mesh &mesh, const LightContext &at, Vec2f u, float uc, SurfaceHit &pt) const {
        const Vec3f &ref = at.p;
        if (!(total_ > 0)) return 0;
        float pk;
        size_t k = triangles_.sampleDiscrete(uc, &pk);
        Vec3f p[3];
        positions(mesh, k, p);
        SphericalTriangle st;
        if (!st.init(ref, p[0], p[1], p[2])) {
            placeAt(mesh, k, squareToTriangle(u), pt);
            return areaToSolidAngle(invTotal_, ref, pt);
        }
        float w[4], warpPdf = 1;
        if (cosineWeights(at, p, w)) {
            u = warp::squareToBilinear(u, w);
            warpPdf = warp::squareToBilinearPdf(u, w);
        }
        placeAt(mesh, k, barycentricsAlong(ref, st.sample(u), p), pt);
        return float(double(pk) * warpPdf / st.solidAngle());
    }
    /// The solid-angle density with which sampleToward(at) yields pt.
    template <class Mesh>
    float pdfToward(const Mesh &mesh, const LightContext &at, const SurfaceHit &pt) const {
        const Vec3f &ref = at.p;
        size_t k;
        if (!(total_ > 0) || !kept(pt.primId, k)) return 0;
        float pk = triangles_.pmf(k);
        Vec3f p[3];
        positions(mesh, k, p);
        SphericalTriangle st;
        if (!st.init(ref, p[0], p[1], p[2])) return areaToSolidAngle(invTotal_, ref, pt);
        float w[4], warpPdf = 1;
        if (cosineWeights(at, p, w)) warpPdf = warp::squareToBilinearPdf(st.invert(normalize(pt.p - ref)), w);
        return float(double(pk) * warpPdf / st.solidAngle());
    }
    float pdf(const SurfaceHit &pt) const {
        size_t k;
        return kept(pt.primId, k) ? invTotal_ : 0;
    }
    float total() const { return total_; }
    /// Whether sampled points come from cached records (for tests).
    bool cached() const { return !cache_.empty(); }

    /// The record of the point with barycentrics b on triangle prim, as a sample gives it:
    /// fillTriangle's, with the triangle's index.
    template <class Mesh>
    static SurfaceHit recordAt(const Mesh &mesh, unsigned prim, Vec2f b) {
        SurfaceHit h;
        mesh.fillTriangle(prim, b.x, b.y, h);
        h.primId = prim;
        return h;
    }

private:
    struct FlatTriangle {
        SurfaceHit at;  // the record at any point (its p and uv are replaced)
        Vec3f p[3];
        Vec2f uv[3];
    };
    static Vec2f squareToTriangle(Vec2f u);  // warp::squareToUniformTriangle
    /// Whether triangle prim is kept, and its place k in prims_.
    bool kept(unsigned prim, size_t &k) const {
        if (allKept_) {
            k = prim;
            return prim < prims_.size();
        }
        auto it = std::lower_bound(prims_.begin(), prims_.end(), prim);
        k = size_t(it - prims_.begin());
        return it != prims_.end() && *it == prim;
    }
    /// The vertices of kept triangle k, as its records place them.
    template <class Mesh>
    void positions(const Mesh &mesh, size_t k, Vec3f p[3]) const {
        if (cache_.empty()) {
            mesh.trianglePositions(prims_[k], p);
        } else {
            for (int c = 0; c < 3; ++c) p[c] = cache_[k].p[c];
        }
    }
    /// The record of kept triangle k at barycentrics b (of its second and third vertices).
    template <class Mesh>
    void placeAt(const Mesh &mesh, size_t k, Vec2f b, SurfaceHit &pt) const {
        if (cache_.empty()) {
            pt = recordAt(mesh, prims_[k], b);
        } else {
            // fillHit's own expressions for the two that vary, so the record is its own.
            const FlatTriangle &f = cache_[k];
            float b0 = 1 - b.x - b.y;
            pt = f.at;
            pt.p = f.p[0] * b0 + f.p[1] * b.x + f.p[2] * b.y;
            pt.pError = mesh.pointError(prims_[k], b.x, b.y, pt.p);
            pt.uv = f.uv[0] * b0 + f.uv[1] * b.x + f.uv[2] * b.y;
        }
    }
    /// From a point on a surface, its receiverCosine to each vertex, at the corners of the
    /// square that SphericalTriangle::sample maps to them; false in a medium.
    static bool cosineWeights(const LightContext &at, const Vec3f p[3], float w[4]) {
        if (!onSurface(at)) return false;
        w[0] = w[1] = receiverCosine(at, p[1]);
        w[2] = receiverCosine(at, p[0]);
        w[3] = receiverCosine(at, p[2]);
        return true;
    }
    /// The barycentrics (of p[1] and p[2]) where the ray from ref along w meets the
    /// triangle's plane, clamped to the triangle (w points into it but for rounding).
    static Vec2f barycentricsAlong(const Vec3f &ref, const Vec3f &w, const Vec3f p[3]);
    std::vector<uint32_t> prims_;  // the kept triangles, in increasing order
    Distribution1D triangles_;     // over prims_
    std::vector<FlatTriangle> cache_;  // per kept triangle, or empty
    bool allKept_ = false;
    float total_ = 0, invTotal_ = 0;
};

class TriangleMesh final : public Shape, public VertexAttributes {
public:
    /// Whether the triangles go to Embree paired into quads: Auto pairs meshes of more
    /// than kPairAbove triangles. (Measured with `musa raybench`, closest hits on wavy
    /// grids, quads against triangles: 1k triangles -8%, 10k -5%, 30k +10%, 100k +10%,
    /// 1M even; the Cornell box's meshes, 36 triangles, -30%. Peak memory on the 1M grid,
    /// bench/scaling.sh: 109 bytes per triangle as triangles, 85 as quads; 83 and 63 in
    /// the compact layout.)
    enum class Pairing { Auto, Always, Never };
    static constexpr size_t kPairAbove = 16384;
    /// Meshes of up to this many triangles, all of them flat (no vertex normals, or the
    /// same three on each triangle), keep each triangle's normals, tangents and shading
    /// frame (84 bytes a triangle, 84 KiB at most), so that a hit computes only its point
    /// and uv: the rest is the same all over a flat triangle, and each costs a square root
    /// and a division to rebuild. (Small: a bigger mesh's hits would miss in its records.)
    static constexpr size_t kFramesUpTo = 1024;

    /// Takes local-space data and bakes `toWorld` in. Degenerate triangles are dropped
    /// (their per-triangle entries in `faceMaterial`, if given and not empty, too), and
    /// the others paired into quads for Embree as `pairing` says. Area
    /// sampling needs setSamplingWeights() first (Scene::build does it for emitters only:
    /// 16 bytes per emitting triangle, and on flat-shaded meshes with up to
    /// TriangleAreaSampler::kMaxCached of them, about 200 bytes each for their records).
    TriangleMesh(MeshData data, const Transform &toWorld, std::vector<uint32_t> *faceMaterial = nullptr,
                 Pairing pairing = Pairing::Auto);

    unsigned attach(RTCDevice device, RTCScene scene) const override;
    /// A hit Embree reports on its primitive primId (a triangle, or a quad at quad
    /// coordinates (u, v)): the record of the point on the triangle it falls in, whose
    /// index goes into h.primId.
    void fillHit(const Ray &ray, unsigned primId, float u, float v, float t, SurfaceHit &h) const override;
    /// The record at barycentrics (b1, b2) of triangle `tri` (its second and third
    /// vertices' weights), as fillHit gives it there; h.primId is not set.
    void fillTriangle(unsigned tri, float b1, float b2, SurfaceHit &h) const;
    /// The vertices of triangle `tri`.
    void trianglePositions(unsigned tri, Vec3f p[3]) const;
    /// The error bound (SurfaceHit::pError) of fillTriangle's point p at those barycentrics.
    Vec3f pointError(unsigned tri, float b1, float b2, const Vec3f &p) const;
    /// How many quads Embree intersects (0 when it intersects triangles).
    size_t quadCount() const { return quads_.size(); }
    Bounds3 bounds() const override;
    /// The cone of the face normals (flat-shaded) or of the vertex normals.
    DirectionCone normalCone() const override;
    size_t primitiveCount() const override { return d_.indices.size() / 3; }
    float area(unsigned primId) const override;
    const MeshData &data() const { return d_; }
    const VertexAttributes *vertexAttributes() const override { return d_.colors.empty() ? nullptr : this; }
    Color3 vertexColor(const SurfaceHit &h) const override;
    /// The colours at the vertices of triangle `tri`.
    void triangleColors(unsigned tri, Color3 c[3]) const;
    /// No vertex normals: the shading normal and tangents are constant on each triangle.
    bool flatShaded() const { return d_.normals.empty(); }
    /// Whether hits read their triangles' kept frames (kFramesUpTo; for tests).
    bool keepsFrames() const { return !frames_.empty(); }

    /// fillHit, fillTriangle and area of a copy of this mesh placed by `toWorld` (an
    /// InstancedMesh): the values a mesh built with that transform would give, up to
    /// rounding.
    void fillHitPlaced(const Transform &toWorld, unsigned prim, float u, float v, SurfaceHit &h) const;
    void fillTrianglePlaced(const Transform &toWorld, unsigned tri, float b1, float b2, SurfaceHit &h) const;
    float areaPlaced(const Transform &toWorld, unsigned primId) const;
    void trianglePositionsPlaced(const Transform &toWorld, unsigned tri, Vec3f p[3]) const;
    Vec3f pointErrorPlaced(const Transform &toWorld, unsigned tri, float b1, float b2, const Vec3f &p) const;

    float sampleArea(Vec2f u, float uc, SurfaceHit &pt) const override { return sampler_.sample(*this, u, uc, pt); }
    float pdfArea(const SurfaceHit &pt) const override { return sampler_.pdf(pt); }
    float sampleToward(const LightContext &at, Vec2f u, float uc, SurfaceHit &pt) const override {
        return sampler_.sampleToward(*this, at, u, uc, pt);
    }
    float pdfToward(const LightContext &at, const SurfaceHit &pt) const override { return sampler_.pdfToward(*this, at, pt); }
    void setSamplingWeights(const std::vector<float> &emissive) override { sampler_.setWeights(*this, emissive); }
    float sampledArea() const override { return sampler_.total(); }
    const TriangleAreaSampler &areaSampler() const { return sampler_; }

private:
    /// The record at barycentrics (b1, b2) of the triangle with vertices i[0], i[1], i[2].
    template <class Space>
    void fillHitIn(const Space &space, const uint32_t *i, float b1, float b2, SurfaceHit &h) const;
    template <class Space>
    void fillEmbreeHit(const Space &space, unsigned prim, float u, float v, SurfaceHit &h) const;
    /// The parts of that record that vary over a flat triangle: the point (from its
    /// vertices p0, p1, p2 as read), its error bound and the uv.
    void placeIn(const Vec3f &p0, const Vec3f &p1, const Vec3f &p2, const uint32_t *i, float b1, float b2,
                 SurfaceHit &h) const;
    /// The triangle a hit on a quad falls in: its index and vertices, and (u, v) made its
    /// barycentrics.
    template <class Space>
    Vec3f pointErrorIn(const Space &space, const uint32_t *i, float b1, float b2, const Vec3f &p) const;
    /// What placing the mesh adds to that bound (instances).
    template <class Space>
    Vec3f placementError(const Space &space, const uint32_t *i, float b0, float b1, float b2, const Vec3f &p) const;
    unsigned quadHitToTriangle(unsigned quad, float &u, float &v, uint32_t i[3]) const;
    /// Fills quads_: consecutive triangles that share an edge first (OBJ quads and
    /// strips), then any two that do (greedy, in triangle order).
    void pairTriangles();

    MeshData d_;
    /// A quad as Embree reads it (v, with a stride of the whole record), and its two
    /// triangles, v0 v1 v3 then v2 v3 v1 (a lone triangle twice): each one's index, and in
    /// the top two bits by how many places its own vertex order turns Embree's. A hit
    /// then reads this record alone to know its triangle and the triangle's vertices.
    struct Quad {
        uint32_t v[4];
        uint32_t tri[2];
    };
    static constexpr int kTurnShift = 30;
    std::vector<Quad> quads_;  // paired meshes only (meshes of fewer than 2^30 triangles)
    std::vector<Vec3f> tangents_;  // per-vertex dp/du directions (meshes with UVs and normals)
    /// What a hit's record holds that is constant over a flat triangle.
    struct FlatFrame {
        Vec3f ng, ns, dpdu, dpdv;
        Frame shading;
    };
    std::vector<FlatFrame> frames_;  // per triangle (kFramesUpTo), or empty
    TriangleAreaSampler sampler_;
};

}  // namespace musa
