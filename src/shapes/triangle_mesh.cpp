#include "shapes/triangle_mesh.h"
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include "core/warp.h"

namespace musa {

TriangleMesh::TriangleMesh(MeshData data, const Transform &toWorld, std::vector<uint32_t> *faceMaterial,
                           Pairing pairing)
    : d_(std::move(data)) {
    if (!d_.colors.empty() && d_.colors.size() != d_.positions.size())
        throw std::invalid_argument("a mesh's vertex colours must be one per vertex");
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
    d_.indices.shrink_to_fit();  // (the loader's growth slack: up to as much again)
    if (faceMaterial) faceMaterial->resize(kept);
    if (pairing == Pairing::Always || (pairing == Pairing::Auto && primitiveCount() > kPairAbove)) pairTriangles();
    // Smooth tangents for shading frames (normal maps): the file's own (a glTF file's
    // TANGENT), else the area-weighted average of the faces' dp/du at each vertex, so frames
    // do not jump at triangle edges.
    if (!d_.tangents.empty()) {
        if (d_.tangents.size() != d_.positions.size())
            throw std::invalid_argument("a mesh's tangents must be one per vertex");
        if (!d_.normals.empty()) {
            tangents_ = std::move(d_.tangents);
            for (auto &t : tangents_) t = toWorld.vector(t);
        }
        d_.tangents = {};
    } else if (!d_.uvs.empty() && !d_.normals.empty()) {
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
    // Small meshes whose triangles are all flat keep their frames (kFramesUpTo). Flat: no
    // vertex normals, or a triangle's three the same (a box's face normals), where the
    // interpolated normal is that one, up to the rounding of the interpolation. Without
    // smooth tangents: they vary over a triangle.
    auto flat = [&](size_t f) {
        const uint32_t *i = &d_.indices[3 * f];
        return d_.normals.empty() || (d_.normals[i[0]] == d_.normals[i[1]] && d_.normals[i[0]] == d_.normals[i[2]]);
    };
    bool keep = tangents_.empty() && quads_.empty() && primitiveCount() <= kFramesUpTo;
    for (size_t f = 0; keep && f < primitiveCount(); ++f) keep = flat(f);
    if (keep) {
        std::vector<FlatFrame> frames(primitiveCount());
        for (size_t f = 0; f < frames.size(); ++f) {
            SurfaceHit h;
            fillTriangle(unsigned(f), 0, 0, h);  // at the first vertex, whose normal is the triangle's
            frames[f] = {h.ng, h.ns, h.dpdu, h.dpdv, h.shading};
        }
        frames_ = std::move(frames);
    }
}

Vec2f TriangleAreaSampler::squareToTriangle(Vec2f u) { return warp::squareToUniformTriangle(u); }

Vec2f TriangleAreaSampler::barycentricsAlong(const Vec3f &ref, const Vec3f &w, const Vec3f p[3]) {
    // Moller and Trumbore's solution for the barycentrics, without the distance.
    Vec3f e1 = p[1] - p[0], e2 = p[2] - p[0], pv = cross(w, e2), tv = ref - p[0], qv = cross(tv, e1);
    float det = dot(e1, pv);
    if (!(std::abs(det) > 0)) return {1.0f / 3, 1.0f / 3};
    float b1 = std::max(0.0f, dot(tv, pv) / det), b2 = std::max(0.0f, dot(w, qv) / det);
    float sum = b1 + b2;
    if (sum > 1) {
        b1 /= sum;
        b2 /= sum;
    }
    return {b1, b2};
}

namespace {
constexpr uint32_t kUnpaired = ~0u;
/// The edge of triangle a (a[r] -> a[r + 1]) that triangle b holds the other way round
/// (b[k] -> b[k + 1] is a[r + 1] -> a[r]): r and k, or false when they share none. (Two
/// triangles that share an edge the same way round face opposite sides: not a quad.)
bool sharedEdge(const uint32_t *a, const uint32_t *b, int &r, int &k) {
    for (r = 0; r < 3; ++r)
        for (k = 0; k < 3; ++k)
            if (b[k] == a[(r + 1) % 3] && b[(k + 1) % 3] == a[r]) return true;
    return false;
}
}  // namespace

void TriangleMesh::pairTriangles() {
    size_t n = primitiveCount();
    if (n >= size_t(1) << kTurnShift) return;  // (the index would not leave room for the turn)
    const uint32_t *idx = d_.indices.data();
    std::vector<uint32_t> partner(n, kUnpaired);
    int r, k;
    for (size_t f = 0; f + 1 < n; ++f)
        if (sharedEdge(idx + 3 * f, idx + 3 * f + 3, r, k)) {
            partner[f] = uint32_t(f + 1);
            partner[f + 1] = uint32_t(f);
            ++f;
        }
    // The rest: every edge of an unpaired triangle, bucketed by the vertex it starts at
    // (counting sort; 12 bytes per such triangle and 4 per vertex, freed on return), so
    // that the twin of a -> b is looked for among the edges that start at b.
    size_t left = size_t(std::count(partner.begin(), partner.end(), kUnpaired));
    if (left > 1) {
        std::vector<uint32_t> start(d_.positions.size() + 1, 0), edges(3 * left);
        for (size_t f = 0; f < n; ++f)
            if (partner[f] == kUnpaired)
                for (int e = 0; e < 3; ++e) ++start[idx[3 * f + size_t(e)] + 1];
        for (size_t v = 1; v < start.size(); ++v) start[v] += start[v - 1];
        std::vector<uint32_t> fill(start.begin(), start.end() - 1);
        for (size_t f = 0; f < n; ++f)
            if (partner[f] == kUnpaired)
                for (int e = 0; e < 3; ++e) edges[fill[idx[3 * f + size_t(e)]]++] = uint32_t(3 * f + size_t(e));
        fill = {};
        for (size_t f = 0; f < n; ++f) {
            for (int e = 0; e < 3 && partner[f] == kUnpaired; ++e) {
                uint32_t from = idx[3 * f + size_t(e)], to = idx[3 * f + size_t((e + 1) % 3)];
                for (uint32_t j = start[to]; j < start[to + 1]; ++j) {
                    size_t g = edges[j] / 3;
                    int ge = int(edges[j] % 3);  // g's edge to -> idx[g's next vertex]
                    if (g == f || partner[g] != kUnpaired || idx[3 * g + size_t((ge + 1) % 3)] != from) continue;
                    partner[f] = uint32_t(g);
                    partner[g] = uint32_t(f);
                    break;
                }
            }
        }
    }
    // A pair (a, b) sharing a's edge x -> y: the quad p x s y, with p and s the vertices
    // off the edge, is Embree's triangles p x y (a) and s y x (b).
    auto entry = [idx](size_t tri, uint32_t c0, uint32_t c1) {  // Embree's corners c0 c1 c2
        uint32_t first = idx[3 * tri], turn = first == c0 ? 0 : first == c1 ? 1 : 2;
        return uint32_t(tri) | turn << kTurnShift;
    };
    size_t paired = size_t(std::count_if(partner.begin(), partner.end(), [](uint32_t p) { return p != kUnpaired; }));
    quads_.reserve(n - paired / 2);
    for (size_t f = 0; f < n; ++f) {
        const uint32_t *a = idx + 3 * f;
        if (partner[f] == kUnpaired) {
            uint32_t t = entry(f, a[0], a[1]);
            quads_.push_back({{a[0], a[1], a[2], a[2]}, {t, t}});
        } else if (partner[f] > f) {
            const uint32_t *b = idx + 3 * size_t(partner[f]);
            sharedEdge(a, b, r, k);
            uint32_t p = a[(r + 2) % 3], x = a[r], y = a[(r + 1) % 3], s = b[(k + 2) % 3];
            quads_.push_back({{p, x, s, y}, {entry(f, p, x), entry(partner[f], s, y)}});
        }
    }
}

unsigned TriangleMesh::quadHitToTriangle(unsigned quad, float &u, float &v, uint32_t i[3]) const {
    // Embree's quad coordinates: weights 1 - u - v, u, v on v0 v1 v3 where u + v <= 1, and
    // u + v - 1, 1 - u, 1 - v on v2 v3 v1 elsewhere. (A lone triangle's quad has no
    // second triangle; rounding may put a hit on its long edge just past u + v = 1.)
    const Quad &q = quads_[quad];
    bool second = u + v > 1 && q.v[2] != q.v[3];
    uint32_t c[3] = {q.v[0], q.v[1], q.v[3]};
    float w[3] = {1 - u - v, u, v};
    if (second) {
        c[0] = q.v[2], c[1] = q.v[3], c[2] = q.v[1];
        w[0] = u + v - 1, w[1] = 1 - u, w[2] = 1 - v;
    }
    uint32_t t = q.tri[second], turn = t >> kTurnShift;
    for (uint32_t k = 0; k < 3; ++k) i[k] = c[(turn + k) % 3];
    u = w[(turn + 1) % 3];
    v = w[(turn + 2) % 3];
    return t & ((1u << kTurnShift) - 1);
}

unsigned TriangleMesh::attach(RTCDevice device, RTCScene scene) const {
    // Embree reads the mesh's own arrays (no copy); the vertex array has one spare element
    // because Embree may load 16 bytes at the last vertex.
    bool quads = !quads_.empty();
    RTCGeometry g = rtcNewGeometry(device, quads ? RTC_GEOMETRY_TYPE_QUAD : RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, d_.positions.data(), 0, sizeof(Vec3f),
                               d_.positions.size());
    if (quads)
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, quads_.data(), 0, sizeof(Quad),
                                   quads_.size());
    else
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, d_.indices.data(), 0,
                                   3 * sizeof(uint32_t), primitiveCount());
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
    /// The error of placing the object-space point at barycentrics b of the triangle with
    /// object-space vertices l: the object-space sum's, carried through the transform; and
    /// that of Embree's own map of a ray from the world to the instance (in float, with
    /// the inverse matrix), as far as it moves the origin of a ray leaving from p, seen
    /// in the world: an error in every direction, for the map mixes the axes.
    Vec3f placementError(const Vec3f *l, const float *b, const Vec3f &p) const {
        Vec3f pl = l[0] * b[0] + l[1] * b[1] + l[2] * b[2];
        Vec3f err = (abs(l[0] * b[0]) + abs(l[1] * b[1]) + abs(l[2] * b[2])) * gamma(7);
        const auto &m = xf.matrix().m, &inv = xf.inverseMatrix().m;
        float norm = 0, invNorm = 0, invShift = 0;  // (infinity norms)
        for (int r = 0; r < 3; ++r) {
            norm = std::max(norm, std::abs(m[r][0]) + std::abs(m[r][1]) + std::abs(m[r][2]));
            invNorm = std::max(invNorm, std::abs(inv[r][0]) + std::abs(inv[r][1]) + std::abs(inv[r][2]));
            invShift = std::max(invShift, std::abs(inv[r][3]));
        }
        float mapError = gamma(8) * norm * (invNorm * maxComponent(abs(p)) + invShift);
        return xf.pointError(pl, err) + Vec3f(mapError);
    }
};
}  // namespace

namespace {
/// The error bound of p = b0 p0 + b1 p1 + b2 p2 (SurfaceHit::pError): pbrt-v4's bound for
/// a barycentric sum (b0 + b1 + b2 = 1), and Embree's own rounding: it intersects in
/// coordinates relative to the ray origin, so its error in the hit's distance from the
/// plane grows with the triangle's extent around the point (|p_i - p| is at most
/// |p1 - p0| + |p2 - p0| in each coordinate).
Vec3f barycentricError(const Vec3f &p0, const Vec3f &p1, const Vec3f &p2, float b0, float b1, float b2) {
    Vec3f extent = abs(p1 - p0) + abs(p2 - p0);
    return (abs(p0 * b0) + abs(p1 * b1) + abs(p2 * b2)) * gamma(7) + Vec3f(maxComponent(extent) * gamma(4));
}
}  // namespace

void TriangleMesh::placeIn(const Vec3f &p0, const Vec3f &p1, const Vec3f &p2, const uint32_t *i, float b1, float b2,
                           SurfaceHit &h) const {
    float b0 = 1 - b1 - b2;
    h.p = p0 * b0 + p1 * b1 + p2 * b2;
    h.pError = barycentricError(p0, p1, p2, b0, b1, b2);
    // (Without UVs, the default parameterisation uv = (b1, b2): vertices at (0,0), (1,0), (0,1).)
    h.uv = d_.uvs.empty() ? Vec2f(b1, b2) : d_.uvs[i[0]] * b0 + d_.uvs[i[1]] * b1 + d_.uvs[i[2]] * b2;
}

template <class Space>
Vec3f TriangleMesh::pointErrorIn(const Space &space, const uint32_t *i, float b1, float b2, const Vec3f &p) const {
    const auto &p0 = space.point(d_.positions[i[0]]), &p1 = space.point(d_.positions[i[1]]),
               &p2 = space.point(d_.positions[i[2]]);
    float b0 = 1 - b1 - b2;
    Vec3f e = barycentricError(p0, p1, p2, b0, b1, b2);
    if constexpr (!std::is_same_v<Space, AsStored>) e += placementError(space, i, b0, b1, b2, p);
    return e;
}

template <class Space>
Vec3f TriangleMesh::placementError(const Space &space, const uint32_t *i, float b0, float b1, float b2,
                                   const Vec3f &p) const {
    const Vec3f l[3] = {d_.positions[i[0]], d_.positions[i[1]], d_.positions[i[2]]};
    const float b[3] = {b0, b1, b2};
    return space.placementError(l, b, p);
}

Vec3f TriangleMesh::pointError(unsigned tri, float b1, float b2, const Vec3f &p) const {
    return pointErrorIn(AsStored{}, &d_.indices[3 * size_t(tri)], b1, b2, p);
}

Vec3f TriangleMesh::pointErrorPlaced(const Transform &toWorld, unsigned tri, float b1, float b2, const Vec3f &p) const {
    return pointErrorIn(Placed{toWorld}, &d_.indices[3 * size_t(tri)], b1, b2, p);
}

template <class Space>
void TriangleMesh::fillHitIn(const Space &space, const uint32_t *i, float b1, float b2, SurfaceHit &h) const {
    // (References, not copies, for the stored case: a copied Vec3f is moved as 8 + 4 bytes
    // through integer registers and read back as floats, and the loads wait on the stores.)
    const auto &p0 = space.point(d_.positions[i[0]]), &p1 = space.point(d_.positions[i[1]]),
               &p2 = space.point(d_.positions[i[2]]);
    float b0 = 1 - b1 - b2;
    placeIn(p0, p1, p2, i, b1, b2, h);
    if constexpr (!std::is_same_v<Space, AsStored>) h.pError += placementError(space, i, b0, b1, b2, h.p);
    Vec3f e1 = p1 - p0, e2 = p2 - p0;
    Vec3f n = cross(e1, e2);
    float n2 = lengthSquared(n);
    // The normals are kept in locals and stored once: copying h.ng to h.ns through memory
    // would load 8 bytes across two 4-byte stores just made, which cannot be forwarded.
    Vec3f ng = n / std::sqrt(n2), ns = ng;
    bool ok;
    if (d_.uvs.empty()) {
        // With the default parameterisation (placeIn), the general solve below reduces to
        // dpdu = e1, dpdv = e2 exactly.
        h.dpdu = e1;
        h.dpdv = e2;
        ok = n2 > 0 && std::isfinite(lengthSquared(e1));
    } else {
        const Vec2f uv0 = d_.uvs[i[0]], uv1 = d_.uvs[i[1]], uv2 = d_.uvs[i[2]];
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

template <class Space>
void TriangleMesh::fillEmbreeHit(const Space &space, unsigned prim, float u, float v, SurfaceHit &h) const {
    if (quads_.empty()) {
        const uint32_t *i = &d_.indices[3 * size_t(prim)];
        h.primId = prim;
        if constexpr (std::is_same_v<Space, AsStored>) {
            if (!frames_.empty()) {
                // The point and uv as fillHitIn places them, the rest as it gave it.
                placeIn(d_.positions[i[0]], d_.positions[i[1]], d_.positions[i[2]], i, u, v, h);
                const FlatFrame &f = frames_[prim];
                h.ng = f.ng;
                h.ns = f.ns;
                h.dpdu = f.dpdu;
                h.dpdv = f.dpdv;
                h.shading = f.shading;
                return;
            }
        }
        fillHitIn(space, i, u, v, h);
        return;
    }
    uint32_t i[3];
    h.primId = quadHitToTriangle(prim, u, v, i);
    fillHitIn(space, i, u, v, h);
}

void TriangleMesh::fillHit(const Ray &, unsigned prim, float u, float v, float, SurfaceHit &h) const {
    fillEmbreeHit(AsStored{}, prim, u, v, h);
}

void TriangleMesh::fillHitPlaced(const Transform &toWorld, unsigned prim, float u, float v, SurfaceHit &h) const {
    fillEmbreeHit(Placed{toWorld}, prim, u, v, h);
}

void TriangleMesh::fillTriangle(unsigned tri, float b1, float b2, SurfaceHit &h) const {
    fillHitIn(AsStored{}, &d_.indices[3 * size_t(tri)], b1, b2, h);
}

void TriangleMesh::fillTrianglePlaced(const Transform &toWorld, unsigned tri, float b1, float b2, SurfaceHit &h) const {
    fillHitIn(Placed{toWorld}, &d_.indices[3 * size_t(tri)], b1, b2, h);
}

Color3 interpolateOnTriangle(const Vec3f p[3], const Color3 c[3], const Vec3f &point) {
    const Vec3f e1 = p[1] - p[0], e2 = p[2] - p[0], d = point - p[0];
    const float d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2), dp1 = dot(d, e1), dp2 = dot(d, e2);
    const float den = d11 * d22 - d12 * d12;
    float b1 = den > 0 ? (d22 * dp1 - d12 * dp2) / den : 0, b2 = den > 0 ? (d11 * dp2 - d12 * dp1) / den : 0;
    b1 = std::clamp(b1, 0.0f, 1.0f);
    b2 = std::clamp(b2, 0.0f, 1.0f - b1);
    return c[0] * (1 - b1 - b2) + c[1] * b1 + c[2] * b2;
}

Color3 TriangleMesh::vertexColor(const SurfaceHit &h) const {
    Vec3f p[3];
    Color3 c[3];
    trianglePositions(h.primId, p);
    triangleColors(h.primId, c);
    return interpolateOnTriangle(p, c, h.p);
}

void TriangleMesh::triangleColors(unsigned tri, Color3 c[3]) const {
    const uint32_t *i = &d_.indices[3 * size_t(tri)];
    for (int k = 0; k < 3; ++k) c[k] = d_.colors[i[k]];
}

void TriangleMesh::trianglePositions(unsigned tri, Vec3f p[3]) const {
    const uint32_t *i = &d_.indices[3 * size_t(tri)];
    for (int c = 0; c < 3; ++c) p[c] = d_.positions[i[c]];
}

void TriangleMesh::trianglePositionsPlaced(const Transform &toWorld, unsigned tri, Vec3f p[3]) const {
    const uint32_t *i = &d_.indices[3 * size_t(tri)];
    for (int c = 0; c < 3; ++c) p[c] = toWorld.point(d_.positions[i[c]]);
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

DirectionCone TriangleMesh::normalCone() const {
    // (An interpolated vertex normal lies within the cone of the three it blends while that
    // cone is narrower than a hemisphere; wider cones soon become every direction anyway.)
    DirectionCone c;
    if (!d_.normals.empty()) {
        for (const Vec3f &n : d_.normals) {
            float l = length(n);
            if (l > 0) c = DirectionCone::unite(c, DirectionCone::of(n / l));
            if (c.isAll()) break;
        }
    } else {
        for (size_t t = 0; t + 2 < d_.indices.size(); t += 3) {
            const uint32_t *i = &d_.indices[t];
            Vec3f n = cross(d_.positions[i[1]] - d_.positions[i[0]], d_.positions[i[2]] - d_.positions[i[0]]);
            float l = length(n);
            if (l > 0) c = DirectionCone::unite(c, DirectionCone::of(n / l));
            if (c.isAll()) break;
        }
    }
    return c.empty() ? DirectionCone::all() : c;
}

float TriangleMesh::area(unsigned prim) const {
    const uint32_t *i = &d_.indices[3 * size_t(prim)];
    return 0.5f * length(cross(d_.positions[i[1]] - d_.positions[i[0]], d_.positions[i[2]] - d_.positions[i[0]]));
}

}  // namespace musa
