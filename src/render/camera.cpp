#include "render/camera.h"
#include "core/warp.h"

namespace musa {

Camera::Camera(const Transform &toWorld, float vfovDeg, float fdist, float aperture, int width, int height)
    : toWorld_(toWorld), vfov_(vfovDeg), fdist_(fdist), aperture_(aperture) {
    setResolution(width, height);
}

void Camera::setResolution(int width, int height) {
    width_ = width;
    height_ = height;
    planeH_ = 2 * std::tan(radians(vfov_) / 2) * fdist_;
    planeW_ = planeH_ * float(width_) / float(height_);
}

Ray Camera::generateRay(Vec2f film, Vec2f uLens) const {
    Vec3f target((film.x / width_ - 0.5f) * planeW_, (0.5f - film.y / height_) * planeH_, -fdist_);
    Vec3f origin(0);
    if (aperture_ > 0) {
        Vec2f d = warp::squareToUniformDisk(uLens) * aperture_;
        origin = Vec3f(d.x, d.y, 0);
    }
    Vec3f o = toWorld_.point(origin);
    Vec3f dir = normalize(toWorld_.vector(target - origin));
    return Ray(o, dir);
}

}  // namespace musa
