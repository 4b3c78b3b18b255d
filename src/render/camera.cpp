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
    // The camera-space point on the plane at film (x, y) is
    // ((x / width - 1/2) planeW, (1/2 - y / height) planeH, -fdist), affine in (x, y).
    origin_ = toWorld_.point(Vec3f(0));
    base_ = toWorld_.vector(Vec3f(-0.5f * planeW_, 0.5f * planeH_, -fdist_));
    dirX_ = toWorld_.vector(Vec3f(planeW_ / float(width_), 0, 0));
    dirY_ = toWorld_.vector(Vec3f(0, -planeH_ / float(height_), 0));
    lensX_ = toWorld_.vector(Vec3f(1, 0, 0));
    lensY_ = toWorld_.vector(Vec3f(0, 1, 0));
}

Ray Camera::generateRay(Vec2f film, Vec2f uLens) const {
    Vec3f dir = base_ + dirX_ * film.x + dirY_ * film.y;
    if (!(aperture_ > 0)) return Ray(origin_, normalize(dir));
    Vec2f d = warp::squareToUniformDisk(uLens) * aperture_;
    Vec3f offset = lensX_ * d.x + lensY_ * d.y;  // from the lens centre, toward the point in focus
    return Ray(origin_ + offset, normalize(dir - offset));
}

}  // namespace musa
