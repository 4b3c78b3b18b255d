// The texture types (textures/registry.cpp): adding one is a line there.
#pragma once
#include "params/registry.h"

namespace musa {

class Texture;
const Registry<const Texture> &textureRegistry();

}  // namespace musa
