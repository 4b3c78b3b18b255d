// Perspective thin-lens camera in the darts convention: it looks down its local -z,
// the image plane at distance fdist is 2 tan(vfov/2) fdist high, and with aperture
// (lens radius) > 0 points at distance fdist are in focus.
#pragma once
#include "core/transform.h"
#include "core/vector.h"
#include "render/pixel_filter.h"

namespace musa {

class Camera {
public:
    /// Looking down -z from the origin, 90 degrees, 512x512.
    Camera() { setResolution(width_, height_); }
    Camera(const Transform &toWorld, float vfovDeg, float fdist, float aperture, int width, int height);

    /// Ray through film position (x, y) in pixels (0,0 = top-left corner) with lens sample uLens.
    Ray generateRay(Vec2f film, Vec2f uLens) const;

    int width() const { return width_; }
    int height() const { return height_; }
    /// Changes the image size, keeping the vertical field of view.
    void setResolution(int width, int height);
    const Transform &toWorld() const { return toWorld_; }
    float vfov() const { return vfov_; }
    /// The pixel reconstruction filter, which places each pixel's samples on the film.
    const PixelFilter &filter() const { return filter_; }
    void setFilter(const PixelFilter &f) { filter_ = f; }

private:
    Transform toWorld_;
    float vfov_ = 90, fdist_ = 1, aperture_ = 0;
    int width_ = 512, height_ = 512;
    PixelFilter filter_;
    float planeW_ = 2, planeH_ = 2;
    // The film mapping in world space (setResolution): the direction through film (x, y)
    // from the lens centre is base_ + x dirX_ + y dirY_; a lens offset (a, b) moves the
    // origin by a lensX_ + b lensY_. Each camera ray then costs no division or matrix.
    Vec3f origin_, base_, dirX_, dirY_, lensX_, lensY_;
};

}  // namespace musa
