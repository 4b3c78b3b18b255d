// The camera in the darts convention: it sits at the origin of its transform, looks down
// its local -z with +y up, and pixel (0, 0) is the image's top-left corner. Projections:
// - perspective (darts', with a thin lens): the image plane at distance fdist is
//   2 tan(vfov/2) fdist high, and with aperture (lens radius) > 0 points at distance fdist
//   are in focus;
// - orthographic: parallel rays along -z from the plane z = 0, the image `height` units
//   high; with aperture > 0 a thin lens focused at fdist, as pbrt-v4's;
// - spherical: every direction, as a lat-long image in the environment map's convention
//   (lights/environment_map.h) turned to face -z: the image centre looks down -z, its
//   right half toward +x, row 0 at +y. Rendering a bare environment map with it (the
//   camera turned 180 degrees about y) gives back the map.
#pragma once
#include "core/transform.h"
#include "core/vector.h"
#include "filters/pixel_filter.h"

namespace musa {

/// The largest image side a scene or a render setting may ask for.
constexpr int kMaxResolution = 16384;

class Camera {
public:
    enum class Projection { Perspective, Orthographic, Spherical };

    /// Looking down -z from the origin, 90 degrees, 512x512.
    Camera() { setResolution(width_, height_); }
    /// A perspective camera.
    Camera(const Transform &toWorld, float vfovDeg, float fdist, float aperture, int width, int height);
    /// An orthographic camera whose image is `imageHeight` units high.
    static Camera orthographic(const Transform &toWorld, float imageHeight, float fdist, float aperture, int width,
                               int height);
    static Camera spherical(const Transform &toWorld, int width, int height);

    /// Ray through film position (x, y) in pixels (0,0 = top-left corner) with lens sample uLens.
    Ray generateRay(Vec2f film, Vec2f uLens) const;

    int width() const { return width_; }
    int height() const { return height_; }
    /// Changes the image size, keeping the vertical field of view (perspective) or the
    /// image's height (orthographic).
    void setResolution(int width, int height);
    const Transform &toWorld() const { return toWorld_; }
    float vfov() const { return vfov_; }
    Projection projection() const { return projection_; }
    /// The pixel reconstruction filter, which places each pixel's samples on the film.
    const PixelFilter &filter() const { return filter_; }
    void setFilter(const PixelFilter &f) { filter_ = f; }

private:
    /// A point on the lens (radius aperture) from the lens centre, in world space.
    Vec3f lensOffset(Vec2f uLens) const;
    Ray orthographicLensRay(const Vec3f &origin, Vec2f uLens) const;
    Projection projection_ = Projection::Perspective;
    Transform toWorld_;
    float vfov_ = 90, fdist_ = 1, aperture_ = 0, orthoHeight_ = 2;
    int width_ = 512, height_ = 512;
    float planeW_ = 2, planeH_ = 2;
    PixelFilter filter_;
    // The film mapping in world space (setResolution): the direction through film (x, y)
    // from the lens centre is base_ + x dirX_ + y dirY_ (perspective; orthographic: the
    // ray's origin, its direction forward_); a lens offset (a, b) moves the origin by
    // a lensX_ + b lensY_, and an orthographic lens's rays meet again toFocus_ from their
    // lens centre; a spherical camera's film (x, y) is the lat-long (x invWidth_, y
    // invHeight_). Each camera ray then costs no division or matrix (but the spherical
    // camera's, rotated by the transform).
    Vec3f origin_, base_, dirX_, dirY_, lensX_, lensY_, forward_, toFocus_;
    float invWidth_ = 0, invHeight_ = 0;
};

}  // namespace musa
