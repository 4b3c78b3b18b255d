// The medium types (media/registry.cpp): homogeneous (the default when "type" is
// absent) and heterogeneous grids.
#pragma once
#include "params/registry.h"

namespace musa {

class Medium;
const Registry<const Medium> &mediumRegistry();

}  // namespace musa
