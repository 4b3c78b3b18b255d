// The registries of every kind of scene object. Each list lives beside its kind
// (textures/registry.cpp, materials/registry.cpp, ...): adding a type is one line there.
#pragma once
#include "scene/registry.h"

namespace musa {

class Texture;
class Material;
class Integrator;

const Registry<const Texture> &textureRegistry();
const Registry<const Material> &materialRegistry();
const Registry<Integrator> &integratorRegistry();

}  // namespace musa
