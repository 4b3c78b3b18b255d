#include "cameras/camera.h"
#include "core/latlong.h"
#include "core/warp.h"

namespace musa {

Camera::Camera(const Transform &toWorld, float vfovDeg, float fdist, float aperture, int width, int height)
    : toWorld_(toWorld), vfov_(vfovDeg), fdist_(fdist), aperture_(aperture) {
    setResolution(width, height);
}

Camera Camera::orthographic(const Transform &toWorld, float imageHeight, float fdist, float aperture, int width,
                            int height) {
    Camera c(toWorld, 90, fdist, aperture, width, height);
    c.projection_ = Projection::Orthographic;
    c.orthoHeight_ = imageHeight;
    c.setResolution(width, height);
    return c;
}

Camera Camera::spherical(const Transform &toWorld, int width, int height) {
    Camera c(toWorld, 90, 1, 0, width, height);
    c.projection_ = Projection::Spherical;
    return c;
}

void Camera::setResolution(int width, int height) {
    width_ = width;
    height_ = height;
    // The camera-space point on the image plane at film (x, y) is
    // ((x / width - 1/2) planeW, (1/2 - y / height) planeH, -fdist) (perspective; at z = 0
    // for orthographic), affine in (x, y).
    float depth = projection_ == Projection::Orthographic ? 0 : fdist_;
    planeH_ = projection_ == Projection::Orthographic ? orthoHeight_ : 2 * std::tan(radians(vfov_) / 2) * fdist_;
    planeW_ = planeH_ * float(width_) / float(height_);
    origin_ = toWorld_.point(Vec3f(0));
    base_ = toWorld_.vector(Vec3f(-0.5f * planeW_, 0.5f * planeH_, -depth));
    dirX_ = toWorld_.vector(Vec3f(planeW_ / float(width_), 0, 0));
    dirY_ = toWorld_.vector(Vec3f(0, -planeH_ / float(height_), 0));
    lensX_ = toWorld_.vector(Vec3f(1, 0, 0));
    lensY_ = toWorld_.vector(Vec3f(0, 1, 0));
    forward_ = normalize(toWorld_.vector(Vec3f(0, 0, -1)));
    toFocus_ = toWorld_.vector(Vec3f(0, 0, -fdist_));
    invWidth_ = 1 / float(width_);
    invHeight_ = 1 / float(height_);
}

Vec3f Camera::lensOffset(Vec2f uLens) const {
    Vec2f d = warp::squareToUniformDisk(uLens) * aperture_;
    return lensX_ * d.x + lensY_ * d.y;
}

Ray Camera::orthographicLensRay(const Vec3f &origin, Vec2f uLens) const {
    // The lens is centred on the ray's origin; its rays meet again at fdist along it.
    Vec3f offset = lensOffset(uLens);
    return Ray(origin + offset, normalize(toFocus_ - offset));
}

Ray Camera::generateRay(Vec2f film, Vec2f uLens) const {
    if (projection_ == Projection::Perspective) {
        Vec3f dir = base_ + dirX_ * film.x + dirY_ * film.y;
        if (!(aperture_ > 0)) return Ray(origin_, normalize(dir));
        Vec3f offset = lensOffset(uLens);
        return Ray(origin_ + offset, normalize(dir - offset));
    }
    if (projection_ == Projection::Orthographic) {
        Vec3f o = origin_ + base_ + dirX_ * film.x + dirY_ * film.y;
        return aperture_ > 0 ? orthographicLensRay(o, uLens) : Ray(o, forward_);
    }
    // Spherical: the environment map's direction for (u, v), turned 180 degrees about y.
    Vec3f d = latLongToDirection(Vec2f(film.x * invWidth_, film.y * invHeight_));
    return Ray(origin_, normalize(toWorld_.vector(Vec3f(-d.x, d.y, -d.z))));
}

}  // namespace musa
