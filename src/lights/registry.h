// The light types (lights/registry.cpp): adding one is a line there. Emissive shapes
// become area lights through their material (materials/diffuse_light.cpp), not here.
#pragma once
#include "params/registry.h"

namespace musa {

class Light;
class Transform;

/// Lights written as entries of "surfaces" that are not shapes (point, spot, sun),
/// placed by the entry's transform.
const Registry<Light, const Transform &> &lightRegistry();
/// Infinite lights an object of "background" describes (environment maps). A colour
/// background is a number or [r, g, b] instead.
const Registry<Light> &backgroundRegistry();

}  // namespace musa
