#include "shapes/instanced_mesh.h"
#include "shapes/embree_scene.h"

namespace musa {

MeshPrototype::~MeshPrototype() {
    for (auto &[device, scene] : scenes_) rtcReleaseScene(scene);
}

RTCScene MeshPrototype::scene(RTCDevice device) const {
    std::lock_guard<std::mutex> guard(lock_);
    for (auto &[d, s] : scenes_)
        if (d == device) return s;
    RTCScene s = rtcNewScene(device);
    bool compact = mesh_->primitiveCount() > EmbreeScene::kCompactAbove;
    rtcSetSceneFlags(s, compact ? RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_COMPACT : RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    mesh_->attach(device, s);
    rtcCommitScene(s);
    scenes_.emplace_back(device, s);
    return s;
}

InstancedMesh::InstancedMesh(std::shared_ptr<const MeshPrototype> prototype, const Transform &toWorld)
    : prototype_(std::move(prototype)), toWorld_(toWorld) {
    for (const Vec3f &p : prototype_->mesh().data().positions) bounds_.expand(toWorld_.point(p));
}

unsigned InstancedMesh::attach(RTCDevice device, RTCScene scene) const {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, prototype_->scene(device));
    float rows[12];  // the object-to-world matrix's top three rows
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) rows[4 * r + c] = toWorld_.matrix().m[size_t(r)][size_t(c)];
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, rows);
    rtcCommitGeometry(g);
    unsigned id = rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    return id;
}

void InstancedMesh::fillHit(const Ray &, unsigned prim, float u, float v, float, SurfaceHit &h) const {
    prototype_->mesh().fillHitPlaced(toWorld_, prim, u, v, h);
}

}  // namespace musa
