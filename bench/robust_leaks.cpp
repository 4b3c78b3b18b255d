// Why musa builds its Embree scenes with RTC_SCENE_FLAG_ROBUST: rays shot from inside
// closed meshes (a UV sphere and a cube whose faces are grids, both with shared vertices)
// must all hit them; this counts the ones that slip through an edge or a vertex, with and
// without the flag, and the single-thread rays/s of each; as Embree triangles, or as the
// quads musa gives Embree for big meshes (consecutive triangles that share an edge, p x y
// and s y x, as the quad p x s y; both meshes here pair up entirely).
// Usage (bench/robust_leaks.sh builds and runs it):
//   robust_leaks [segments] [rays] [0 sphere | 1 cube] [0 triangles | 1 quads]
#include <embree3/rtcore.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>
#include <chrono>
struct V { float x, y, z; };
int main(int argc, char **argv) {
    int seg = argc > 1 ? atoi(argv[1]) : 256;
    long rays = argc > 2 ? atol(argv[2]) : 20000000;
    int kind = argc > 3 ? atoi(argv[3]) : 0;  // 0 UV sphere, 1 cube grid
    bool quads = argc > 4 && atoi(argv[4]) == 1;
    std::vector<V> v; std::vector<unsigned> idx;
    if (kind == 0) {
        int rings = seg / 2;
        v.push_back({0, 1, 0});
        for (int r = 1; r < rings; ++r)
            for (int s = 0; s < seg; ++s) {
                double th = M_PI * r / rings, ph = 2 * M_PI * s / seg;
                v.push_back({float(sin(th) * cos(ph)), float(cos(th)), float(sin(th) * sin(ph))});
            }
        v.push_back({0, -1, 0});
        auto at = [&](int r, int s) { return unsigned(1 + (r - 1) * seg + (s % seg)); };
        for (int s = 0; s < seg; ++s) idx.insert(idx.end(), {0u, at(1, s + 1), at(1, s)});
        for (int r = 1; r + 1 < rings; ++r)
            for (int s = 0; s < seg; ++s) {
                idx.insert(idx.end(), {at(r, s), at(r, s + 1), at(r + 1, s)});
                idx.insert(idx.end(), {at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
            }
        unsigned south = unsigned(v.size() - 1);
        for (int s = 0; s < seg; ++s) idx.insert(idx.end(), {south, at(rings - 1, s), at(rings - 1, s + 1)});
    } else {  // a cube [-1,1]^3 with each face a seg x seg grid of quads (2 triangles), shared vertices
        auto key = [&](int a, int b, int c) { return (long(a) * (seg + 1) + b) * (seg + 1) + c; };
        std::vector<int> map(size_t(seg + 1) * (seg + 1) * (seg + 1), -1);
        auto vert = [&](int a, int b, int c) {
            int &m = map[size_t(key(a, b, c))];
            if (m < 0) { m = int(v.size()); v.push_back({-1 + 2.f * a / seg, -1 + 2.f * b / seg, -1 + 2.f * c / seg}); }
            return unsigned(m);
        };
        for (int f = 0; f < 6; ++f) {
            int axis = f / 2, side = (f % 2) * seg;
            for (int i = 0; i < seg; ++i) for (int j = 0; j < seg; ++j) {
                auto P = [&](int a, int b) { int c[3]; c[axis] = side; c[(axis + 1) % 3] = a; c[(axis + 2) % 3] = b; return vert(c[0], c[1], c[2]); };
                idx.insert(idx.end(), {P(i, j), P(i + 1, j), P(i + 1, j + 1)});
                idx.insert(idx.end(), {P(i, j), P(i + 1, j + 1), P(i, j + 1)});
            }
        }
    }
    v.push_back({0, 0, 0});  // spare element for Embree's 16-byte loads
    std::vector<unsigned> quad;  // consecutive pairs; a triangle left alone repeats its last vertex
    for (size_t f = 0; quads && f < idx.size() / 3; ++f) {
        const unsigned *a = &idx[3 * f], *b = a + 3;
        bool paired = false;
        for (int r = 0; r < 3 && !paired && f + 1 < idx.size() / 3; ++r)
            for (int k = 0; k < 3 && !paired; ++k)
                if (b[k] == a[(r + 1) % 3] && b[(k + 1) % 3] == a[r]) {
                    quad.insert(quad.end(), {a[(r + 2) % 3], a[r], b[(k + 2) % 3], a[(r + 1) % 3]});
                    paired = true;
                }
        if (!paired) quad.insert(quad.end(), {a[0], a[1], a[2], a[2]});
        f += paired;
    }
    for (int robust = 0; robust < 2; ++robust) {
        RTCDevice dev = rtcNewDevice(nullptr);
        RTCScene sc = rtcNewScene(dev);
        rtcSetSceneFlags(sc, robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
        rtcSetSceneBuildQuality(sc, RTC_BUILD_QUALITY_HIGH);
        RTCGeometry g = rtcNewGeometry(dev, quads ? RTC_GEOMETRY_TYPE_QUAD : RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, v.data(), 0, sizeof(V), v.size() - 1);
        if (quads)
            rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, quad.data(), 0, 16, quad.size() / 4);
        else
            rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, idx.data(), 0, 12, idx.size() / 3);
        rtcCommitGeometry(g); rtcAttachGeometry(sc, g); rtcReleaseGeometry(g); rtcCommitScene(sc);
        std::mt19937_64 rng(7);
        std::uniform_real_distribution<float> U(-1, 1);
        long miss = 0;
        auto t0 = std::chrono::steady_clock::now();
        for (long k = 0; k < rays; ++k) {
            float ox, oy, oz;
            do { ox = U(rng) * 0.5f; oy = U(rng) * 0.5f; oz = U(rng) * 0.5f; } while (ox*ox+oy*oy+oz*oz > 0.25f);
            float dx, dy, dz, l;
            do { dx = U(rng); dy = U(rng); dz = U(rng); l = dx*dx+dy*dy+dz*dz; } while (l > 1 || l < 1e-4f);
            l = std::sqrt(l);
            RTCIntersectContext ctx; rtcInitIntersectContext(&ctx);
            RTCRayHit rh{};
            rh.ray.org_x = ox; rh.ray.org_y = oy; rh.ray.org_z = oz;
            rh.ray.dir_x = dx / l; rh.ray.dir_y = dy / l; rh.ray.dir_z = dz / l;
            rh.ray.tnear = 0; rh.ray.tfar = INFINITY; rh.ray.mask = ~0u;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(sc, &ctx, &rh);
            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) ++miss;
        }
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        printf("%s: %zu triangles as %zu %s, %ld rays, %ld escaped (%.3g per million), %.2f Mrays/s\n",
               robust ? "robust" : "none  ", idx.size() / 3, quads ? quad.size() / 4 : idx.size() / 3,
               quads ? "quads" : "triangles", rays, miss, 1e6 * double(miss) / double(rays), rays / s / 1e6);
        rtcReleaseScene(sc); rtcReleaseDevice(dev);
    }
}
