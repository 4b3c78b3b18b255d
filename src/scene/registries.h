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

/// Adds a material type (a plugin: an embedding program's own BSDF, or a test's). Call
/// before loading scenes; not thread-safe with loading.
void registerMaterial(std::initializer_list<const char *> names, Registry<const Material>::Factory factory);

}  // namespace musa
