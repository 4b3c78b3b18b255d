#include "shapes/embree_scene.h"
#include <algorithm>
#include <stdexcept>
#include <string>

namespace musa {


namespace {
// Embree calls this from its own code: record the message, report it after the call.
thread_local std::string lastEmbreeError;
void embreeError(void *, RTCError code, const char *str) {
    if (code != RTC_ERROR_NONE) lastEmbreeError = str ? str : "unknown error";
}
void checkEmbree(RTCDevice device, const char *what) {
    if (rtcGetDeviceError(device) != RTC_ERROR_NONE)
        throw std::runtime_error(std::string("Embree failed to ") + what + ": " + lastEmbreeError);
}
}  // namespace

EmbreeScene::EmbreeScene() {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("cannot create the Embree device");
    rtcSetDeviceErrorFunction(device_, embreeError, nullptr);
    packetWidth_ = rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) ? 16 : 8;
}

EmbreeScene::~EmbreeScene() {
    if (scene_) rtcReleaseScene(scene_);
    if (passScene_) rtcReleaseScene(passScene_);
    if (device_) rtcReleaseDevice(device_);
}

namespace {
bool passesThrough(const Shape &s) {
    for (const Material *m : s.materials())
        if (m && m->isInterface()) return true;
    return false;
}
void attachTo(RTCDevice device, RTCScene scene, const Shape &s, unsigned mask, std::vector<const Shape *> &byGeomId) {
    unsigned id = s.attach(device, scene);
    RTCGeometry g = rtcGetGeometry(scene, id);
    rtcSetGeometryMask(g, mask);
    rtcCommitGeometry(g);
    if (id >= byGeomId.size()) byGeomId.resize(id + 1, nullptr);
    byGeomId[id] = &s;
}
}  // namespace

void EmbreeScene::build(const std::vector<ShapePtr> &shapes, Layout layout, bool robust) {
    if (scene_) rtcReleaseScene(scene_);
    if (passScene_) rtcReleaseScene(passScene_);
    passScene_ = nullptr;
    scene_ = rtcNewScene(device_);
    primitives_ = 0;  // triangles, plus one per sphere or quad
    for (const auto &s : shapes) primitives_ += s->primitiveCount();
    compact_ = layout == Layout::Compact || (layout == Layout::Auto && primitives_ > kCompactAbove);
    const RTCSceneFlags robustFlag = robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE;
    rtcSetSceneFlags(scene_, compact_ ? RTCSceneFlags(robustFlag | RTC_SCENE_FLAG_COMPACT) : robustFlag);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
    byGeomId_.clear();
    byPassGeomId_.clear();
    for (const auto &s : shapes) {
        bool pass = passesThrough(*s);
        attachTo(device_, scene_, *s, pass ? kPassThroughMask : kOpaqueMask, byGeomId_);
        if (!pass) continue;
        if (!passScene_) {
            passScene_ = rtcNewScene(device_);
            rtcSetSceneFlags(passScene_, robustFlag);
            rtcSetSceneBuildQuality(passScene_, RTC_BUILD_QUALITY_HIGH);
        }
        attachTo(device_, passScene_, *s, ~0u, byPassGeomId_);
    }
    rtcCommitScene(scene_);
    if (passScene_) rtcCommitScene(passScene_);
    checkEmbree(device_, "build the scene");
}

namespace {
RTCRayHit toEmbree(const Ray &ray) {
    RTCRayHit rh;
    rh.ray.org_x = ray.o.x;
    rh.ray.org_y = ray.o.y;
    rh.ray.org_z = ray.o.z;
    rh.ray.dir_x = ray.d.x;
    rh.ray.dir_y = ray.d.y;
    rh.ray.dir_z = ray.d.z;
    rh.ray.tnear = ray.tmin;
    rh.ray.tfar = ray.tmax;
    rh.ray.time = 0;
    rh.ray.mask = ~0u;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
}
}  // namespace

float EmbreeScene::nearestHitDistance(const Ray &ray) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh = toEmbree(ray);
    rtcIntersect1(scene_, &ctx, &rh);
    return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? INFINITY : rh.ray.tfar;
}

bool EmbreeScene::intersectIn(RTCScene scene, const std::vector<const Shape *> &byGeomId, const Ray &ray,
                              SurfaceHit &hit, unsigned mask) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh = toEmbree(ray);
    rh.ray.mask = mask;
    rtcIntersect1(scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    fill(byGeomId, ray, rh.hit.geomID, rh.hit.instID[0], rh.hit.primID, rh.hit.u, rh.hit.v, rh.ray.tfar, hit);
    return true;
}

void EmbreeScene::fill(const std::vector<const Shape *> &byGeomId, const Ray &ray, unsigned geomId, unsigned instId,
                       unsigned primId, float u, float v, float t, SurfaceHit &hit) const {
    // A hit inside an instance (InstancedMesh) names the instance in instID and the mesh's
    // own geometry (0 in its scene) in geomID.
    const Shape *s = byGeomId[instId != RTC_INVALID_GEOMETRY_ID ? instId : geomId];
    hit.t = t;
    hit.shape = s;
    hit.attributes = s->vertexAttributes();
    hit.primId = primId;
    s->fillHit(ray, primId, u, v, t, hit);
    hit.material = s->material(hit.primId);  // (fillHit may have mapped Embree's primitive to its own)
    hit.toViewer = -normalize(ray.d);
}

bool EmbreeScene::occludedBy(const Ray &ray, unsigned mask) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay r;
    r.org_x = ray.o.x;
    r.org_y = ray.o.y;
    r.org_z = ray.o.z;
    r.dir_x = ray.d.x;
    r.dir_y = ray.d.y;
    r.dir_z = ray.d.z;
    r.tnear = ray.tmin;
    r.tfar = ray.tmax;
    r.time = 0;
    r.mask = mask;
    r.id = 0;
    r.flags = 0;
    ++rayCount;
    ++shadowRayCount;
    rtcOccluded1(scene_, &ctx, &r);
    return r.tfar < 0;
}

namespace {
template <typename RayN, int W = EmbreeScene::kPacket>
void setLanes(RayN &r, const Ray *rays, int n = W) {
    for (int k = 0; k < n; ++k) {
        const Ray &ray = rays[k];
        r.org_x[k] = ray.o.x;
        r.org_y[k] = ray.o.y;
        r.org_z[k] = ray.o.z;
        r.dir_x[k] = ray.d.x;
        r.dir_y[k] = ray.d.y;
        r.dir_z[k] = ray.d.z;
        r.tnear[k] = ray.tmin;
        r.tfar[k] = ray.tmax;
        r.time[k] = 0;
        r.mask[k] = ~0u;
        r.id[k] = unsigned(k);
        r.flags[k] = 0;
    }
}
}  // namespace

void EmbreeScene::nearestHitDistances(const Ray *rays, float *t) const {
    static_assert(kPacket == 8, "the packet queries use RTCRayHit8");
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit8 rh;
    setLanes(rh.ray, rays);
    alignas(32) int valid[kPacket];
    for (int k = 0; k < kPacket; ++k) {
        valid[k] = -1;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, scene_, &ctx, &rh);
    for (int k = 0; k < kPacket; ++k) t[k] = rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? INFINITY : rh.ray.tfar[k];
}

void EmbreeScene::occluded(const Ray *rays, bool *blocked) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay8 r;
    setLanes(r, rays);
    alignas(32) int valid[kPacket];
    for (int k = 0; k < kPacket; ++k) valid[k] = -1;
    rtcOccluded8(valid, scene_, &ctx, &r);
    for (int k = 0; k < kPacket; ++k) blocked[k] = r.tfar[k] < 0;
}

namespace {
template <int W>
struct Packet;
template <>
struct Packet<8> {
    using RayHit = RTCRayHit8;
    using Ray = RTCRay8;
    static void intersect(const int *valid, RTCScene s, RTCIntersectContext *c, RayHit *r) { rtcIntersect8(valid, s, c, r); }
    static void occluded(const int *valid, RTCScene s, RTCIntersectContext *c, Ray *r) { rtcOccluded8(valid, s, c, r); }
};
template <>
struct Packet<16> {
    using RayHit = RTCRayHit16;
    using Ray = RTCRay16;
    static void intersect(const int *valid, RTCScene s, RTCIntersectContext *c, RayHit *r) { rtcIntersect16(valid, s, c, r); }
    static void occluded(const int *valid, RTCScene s, RTCIntersectContext *c, Ray *r) { rtcOccluded16(valid, s, c, r); }
};
}  // namespace

template <int W>
void EmbreeScene::intersectPackets(const Ray *rays, size_t n, SurfaceHit *hits, uint8_t *found, bool coherent) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    alignas(64) typename Packet<W>::RayHit rh;
    alignas(64) int valid[W];
    for (size_t first = 0; first < n; first += W) {
        const int lanes = int(std::min<size_t>(W, n - first));
        setLanes<decltype(rh.ray), W>(rh.ray, rays + first, lanes);
        for (int k = 0; k < W; ++k) {
            valid[k] = k < lanes ? -1 : 0;
            rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
        }
        Packet<W>::intersect(valid, scene_, &ctx, &rh);
        for (int k = 0; k < lanes; ++k) {
            const size_t i = first + size_t(k);
            found[i] = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
            if (found[i])
                fill(byGeomId_, rays[i], rh.hit.geomID[k], rh.hit.instID[0][k], rh.hit.primID[k], rh.hit.u[k],
                     rh.hit.v[k], rh.ray.tfar[k], hits[i]);
        }
    }
    rayCount += n;
}

template <int W>
void EmbreeScene::occludedPackets(const Ray *rays, size_t n, uint8_t *blocked) const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    alignas(64) typename Packet<W>::Ray r;
    alignas(64) int valid[W];
    for (size_t first = 0; first < n; first += W) {
        const int lanes = int(std::min<size_t>(W, n - first));
        setLanes<decltype(r), W>(r, rays + first, lanes);
        for (int k = 0; k < W; ++k) valid[k] = k < lanes ? -1 : 0;
        Packet<W>::occluded(valid, scene_, &ctx, &r);
        for (int k = 0; k < lanes; ++k) blocked[first + size_t(k)] = r.tfar[k] < 0;
    }
    rayCount += n;
    shadowRayCount += n;
}

void EmbreeScene::intersect(const Ray *rays, size_t n, SurfaceHit *hits, uint8_t *found, bool coherent) const {
    if (packetWidth_ == 16)
        intersectPackets<16>(rays, n, hits, found, coherent);
    else
        intersectPackets<8>(rays, n, hits, found, coherent);
}

void EmbreeScene::occluded(const Ray *rays, size_t n, uint8_t *blocked) const {
    if (packetWidth_ == 16)
        occludedPackets<16>(rays, n, blocked);
    else
        occludedPackets<8>(rays, n, blocked);
}

}  // namespace musa
