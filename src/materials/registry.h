// The material types (materials/registry.cpp): adding one is a line there.
#pragma once
#include "params/registry.h"

namespace musa {

class Material;
const Registry<const Material> &materialRegistry();

/// Adds a material type (a plugin: an embedding program's own BSDF, or a test's). Call
/// before loading scenes; not thread-safe with loading.
void registerMaterial(std::initializer_list<const char *> names, Registry<const Material>::Factory factory);

}  // namespace musa
