// The camera types (cameras/registry.cpp): adding one is a line there.
#pragma once
#include "params/registry.h"

namespace musa {

class Camera;
/// A camera of the scene's "camera" object, with its pixel filter. Its "medium" is read by
/// the loader, once media exist.
const Registry<const Camera> &cameraRegistry();

}  // namespace musa
