// The integrator types (integrators/registry.cpp): adding one is a line there.
#pragma once
#include "params/registry.h"

namespace musa {

class Integrator;
const Registry<const Integrator> &integratorRegistry();

}  // namespace musa
