#include "shapes/triangle_mesh.h"
#include <cstring>
#include "core/warp.h"

namespace musa {

TriangleMesh::TriangleMesh(MeshData data, const Transform &toWorld, std::vector<uint32_t> *faceMaterial)
    : d_(std::move(data)) {
    d_.positions.reserve(d_.positions.size() + 1);  // the spare element Embree may read (attach())
    for (auto &p : d_.positions) p = toWorld.point(p);
    for (auto &n : d_.normals) {
        n = toWorld.normal(n);
        float l = length(n);
        n = l > 0 ? n / l : Vec3f(0);
    }
    // Drop degenerate triangles (in place): they have no normal and Embree never needs them.
    if (faceMaterial && faceMaterial->empty()) faceMaterial = nullptr;
    size_t kept = 0;
    for (size_t f = 0; f * 3 < d_.indices.size(); ++f) {
        const uint32_t *i = &d_.indices[3 * f];
        Vec3f c = cross(d_.positions[i[1]] - d_.positions[i[0]], d_.positions[i[2]] - d_.positions[i[0]]);
        if (!(lengthSquared(c) > 0) || !std::isfinite(lengthSquared(c))) continue;
        if (kept != f) {
            std::copy(i, i + 3, &d_.indices[3 * kept]);
            if (faceMaterial) (*faceMaterial)[kept] = (*faceMaterial)[f];
        }
        ++kept;
    }
    d_.indices.resize(3 * kept);
    if (faceMaterial) faceMaterial->resize(kept);
    // Smooth tangents for shading frames (normal maps): the area-weighted average of the
    // faces' dp/du at each vertex, so frames do not jump at triangle edges.
    if (!d_.uvs.empty() && !d_.normals.empty()) {
        tangents_.assign(d_.positions.size(), Vec3f(0));
        for (size_t f = 0; f < primitiveCount(); ++f) {
            const uint32_t *i = &d_.indices[3 * f];
            Vec3f e1 = d_.positions[i[1]] - d_.positions[i[0]], e2 = d_.positions[i[2]] - d_.positions[i[0]];
            Vec2f d1 = d_.uvs[i[1]] - d_.uvs[i[0]], d2 = d_.uvs[i[2]] - d_.uvs[i[0]];
            float det = d1.x * d2.y - d1.y * d2.x;
            if (!(std::abs(det) > 1e-12f)) continue;
            Vec3f dpdu = (e1 * d2.y - e2 * d1.y) * (std::copysign(1.0f, det));  // length ~ area
            for (int k = 0; k < 3; ++k) tangents_[i[k]] += dpdu;
        }
    }
}

Vec2f TriangleAreaSampler::squareToTriangle(Vec2f u) { return warp::squareToUniformTriangle(u); }

unsigned TriangleMesh::attach(RTCDevice device, RTCScene scene) const {
    // Embree reads the mesh's own arrays (no copy); the vertex array has one spare element
    // because Embree may load 16 bytes at the last vertex.
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, d_.positions.data(), 0, sizeof(Vec3f),
                               d_.positions.size());
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, d_.indices.data(), 0, 3 * sizeof(uint32_t),
                               d_.indices.size() / 3);
    rtcCommitGeometry(g);
    unsigned id = rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    return id;
}

namespace {
/// Reads a mesh's vertex data as stored (world space, for meshes built with their
/// transform baked in).
struct AsStored {
    const Vec3f &point(const Vec3f &p) const { return p; }
    const Vec3f &vector(const Vec3f &v) const { return v; }
    const Vec3f &unitNormal(const Vec3f &n) const { return n; }
};
/// Reads it as placed by a transform (an instance): what the constructor would have
/// stored had it been given that transform.
struct Placed {
    const Transform &xf;
    Vec3f point(const Vec3f &p) const { return xf.point(p); }
    Vec3f vector(const Vec3f &v) const { return xf.vector(v); }
    Vec3f unitNormal(const Vec3f &n) const {
        Vec3f w = xf.normal(n);
        float l = length(w);
        return l > 0 ? w / l : Vec3f(0);
    }
};
}  // namespace

template <class Space>
void TriangleMesh::fillHitIn(const Space &space, unsigned prim, float b1, float b2, SurfaceHit &h) const {
    const uint32_t *i = &d_.indices[3 * size_t(prim)];
    // (References, not copies, for the stored case: a copied Vec3f is moved as 8 + 4 bytes
    // through integer registers and read back as floats, and the loads wait on the stores.)
    const auto &p0 = space.point(d_.positions[i[0]]), &p1 = space.point(d_.positions[i[1]]),
               &p2 = space.point(d_.positions[i[2]]);
    float b0 = 1 - b1 - b2;
    h.p = p0 * b0 + p1 * b1 + p2 * b2;
    Vec3f e1 = p1 - p0, e2 = p2 - p0;
    Vec3f n = cross(e1, e2);
    float n2 = lengthSquared(n);
    // The normals are kept in locals and stored once: copying h.ng to h.ns through memory
    // would load 8 bytes across two 4-byte stores just made, which cannot be forwarded.
    Vec3f ng = n / std::sqrt(n2), ns = ng;
    bool ok;
    if (d_.uvs.empty()) {
        // The default parameterisation, uv = (b1, b2) (vertices at (0,0), (1,0), (0,1)):
        // the general solve below reduces to dpdu = e1, dpdv = e2 exactly.
        h.uv = Vec2f(b1, b2);
        h.dpdu = e1;
        h.dpdv = e2;
        ok = n2 > 0 && std::isfinite(lengthSquared(e1));
    } else {
        const Vec2f uv0 = d_.uvs[i[0]], uv1 = d_.uvs[i[1]], uv2 = d_.uvs[i[2]];
        h.uv = uv0 * b0 + uv1 * b1 + uv2 * b2;
        // Tangents from the UV parameterisation (solve [e1 e2] = [dpdu dpdv] * duv).
        Vec2f d1 = uv1 - uv0, d2 = uv2 - uv0;
        float det = d1.x * d2.y - d1.y * d2.x;
        ok = std::abs(det) > 1e-12f;
        if (ok) {
            float inv = 1 / det;
            h.dpdu = (e1 * d2.y - e2 * d1.y) * inv;
            h.dpdv = (e2 * d1.x - e1 * d2.x) * inv;
            ok = lengthSquared(cross(h.dpdu, h.dpdv)) > 0 && std::isfinite(lengthSquared(h.dpdu));
        }
    }
    if (!ok) coordinateSystem(ng, h.dpdu, h.dpdv);
    if (!tangents_.empty()) {
        Vec3f t = space.vector(tangents_[i[0]] * b0 + tangents_[i[1]] * b1 + tangents_[i[2]] * b2);
        float lt = length(t), lu = length(h.dpdu);
        if (lt > 0 && std::isfinite(lt)) h.dpdu = t * (lu / lt);
    }
    if (!d_.normals.empty()) {
        Vec3f n = space.unitNormal(d_.normals[i[0]]) * b0 + space.unitNormal(d_.normals[i[1]]) * b1 +
                  space.unitNormal(d_.normals[i[2]]) * b2;
        float l = length(n);
        if (l > 0) {
            ns = n / l;
            if (dot(ng, ns) < 0) ng = -ng;  // the geometric normal follows the shading side
        }
    }
    h.ng = ng;
    h.ns = ns;
    h.shading = Frame(ns, h.dpdu);
}

void TriangleMesh::fillHit(const Ray &, unsigned prim, float b1, float b2, float, SurfaceHit &h) const {
    fillHitIn(AsStored{}, prim, b1, b2, h);
}

void TriangleMesh::fillHitPlaced(const Transform &toWorld, unsigned prim, float b1, float b2, SurfaceHit &h) const {
    fillHitIn(Placed{toWorld}, prim, b1, b2, h);
}

float TriangleMesh::areaPlaced(const Transform &toWorld, unsigned prim) const {
    const uint32_t *i = &d_.indices[3 * size_t(prim)];
    Vec3f p0 = toWorld.point(d_.positions[i[0]]);
    return 0.5f * length(cross(toWorld.point(d_.positions[i[1]]) - p0, toWorld.point(d_.positions[i[2]]) - p0));
}

Bounds3 TriangleMesh::bounds() const {
    Bounds3 b;
    for (const auto &p : d_.positions) b.expand(p);
    return b;
}

float TriangleMesh::area(unsigned prim) const {
    const uint32_t *i = &d_.indices[3 * size_t(prim)];
    return 0.5f * length(cross(d_.positions[i[1]] - d_.positions[i[0]], d_.positions[i[2]] - d_.positions[i[0]]));
}

}  // namespace musa
