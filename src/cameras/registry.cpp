#include "cameras/registry.h"
#include <cmath>
#include "cameras/camera.h"
#include "filters/pixel_filter.h"
#include "filters/registry.h"

namespace musa {

namespace {

using CameraPtr = std::shared_ptr<const Camera>;

/// Keys that have no meaning for a projection are refused by name.
void refuse(const Props &c, Keys keys, const std::string &why) {
    if (c.has(keys)) c.fail("\"" + c.keyOf(keys) + "\" has no meaning for " + why, keys);
}

/// "resolution": [w, h], 512x512 when absent.
void readResolution(const Props &c, int &w, int &h) {
    w = h = 512;
    if (const json *r = c.find({"resolution"})) {
        JsonPath at = c.pathOf(c.keyOf({"resolution"}));
        Vec2f res = c.getVec2({"resolution"}, Vec2f(512, 512));
        if (res.x != std::floor(res.x) || res.y != std::floor(res.y) || res.x < 1 || res.y < 1 ||
            res.x > kMaxResolution || res.y > kMaxResolution)
            c.failAt(at, "expected a resolution of whole numbers between 1 and " + std::to_string(kMaxResolution) +
                             " per side, got " + describeJson(*r));
        w = int(res.x);
        h = int(res.y);
    }
}

/// What every camera reads after its projection's keys: the size, the filter, and the
/// medium it sits in (read by the loader once media exist).
CameraPtr finish(Camera cam, const Props &c, LoadContext &ctx) {
    c.ignore({"medium"});
    cam.setFilter(readPixelFilter(c, ctx));
    return std::make_shared<Camera>(cam);
}

/// "aperture" (lens radius), or "aperture_diameter"; 0 (a pinhole) when absent.
float readAperture(const Props &c) {
    float aperture = c.getPositive({"aperture"}, 0, true);
    if (c.has({"aperture_diameter"})) aperture = c.getPositive({"aperture_diameter"}, 0, true) / 2;
    return aperture;
}

CameraPtr createPerspective(const Props &c, LoadContext &ctx) {
    Transform xf = c.getTransform({"transform"});
    float vfov = c.getPositive({"vfov", "vertical_fov", "fov"}, 90);
    if (vfov >= 180) c.fail("expected a vertical field of view below 180 degrees", {"vfov", "vertical_fov", "fov"});
    float fdist = c.getPositive({"fdist", "focus_distance"}, 1);
    float aperture = readAperture(c);
    int w, h;
    readResolution(c, w, h);
    return finish(Camera(xf, vfov, fdist, aperture, w, h), c, ctx);
}

CameraPtr createOrthographic(const Props &c, LoadContext &ctx) {
    Transform xf = c.getTransform({"transform"});
    refuse(c, {"vfov", "vertical_fov", "fov"}, "an orthographic camera (its image is \"height\" units high)");
    float imageHeight = c.getPositive({"height"}, 2);
    float fdist = c.getPositive({"fdist", "focus_distance"}, 1);
    float aperture = readAperture(c);
    int w, h;
    readResolution(c, w, h);
    return finish(Camera::orthographic(xf, imageHeight, fdist, aperture, w, h), c, ctx);
}

CameraPtr createSpherical(const Props &c, LoadContext &ctx) {
    Transform xf = c.getTransform({"transform"});
    refuse(c, {"vfov", "vertical_fov", "fov"}, "a spherical camera (it sees every direction)");
    refuse(c, {"fdist", "focus_distance"}, "a spherical camera (it has no lens)");
    refuse(c, {"aperture"}, "a spherical camera (it has no lens)");
    refuse(c, {"aperture_diameter"}, "a spherical camera (it has no lens)");
    std::string mapping = canonicalName(c.getString({"mapping"}, "equirectangular"));
    if (mapping != "equirectangular")
        c.fail("a spherical camera's mapping must be \"equirectangular\" (the environment map's lat-long), got \"" +
                   mapping + "\"",
               {"mapping"});
    int w, h;
    readResolution(c, w, h);
    return finish(Camera::spherical(xf, w, h), c, ctx);
}

}  // namespace

const Registry<const Camera> &cameraRegistry() {
    static const Registry<const Camera> r = [] {
        Registry<const Camera> reg("camera", "perspective");
        reg.add({"perspective", "thinlens", "thin_lens", "pinhole"}, createPerspective);
        reg.add({"orthographic", "ortho"}, createOrthographic);
        reg.add({"spherical", "environment", "equirectangular"}, createSpherical);
        return reg;
    }();
    return r;
}

}  // namespace musa
