// The lat-long (equirectangular) mapping of the environment map and the spherical camera,
// Mitsuba 3's envmap convention: (u, v) in [0, 1]^2 is the direction with phi = 2 pi u,
// theta = pi v, (sin theta sin phi, cos theta, -sin theta cos phi), so v = 0 is +y and
// u = 0.5 faces +z.
#pragma once
#include "core/trig.h"
#include "core/vector.h"

namespace musa {

inline Vec3f latLongToDirection(Vec2f uv) {
    float sp, cp, st, ct;
    sinCos2Pi(uv.x, sp, cp);
    sinCos2Pi(0.5f * uv.y, st, ct);
    return {st * sp, ct, -st * cp};
}

}  // namespace musa
