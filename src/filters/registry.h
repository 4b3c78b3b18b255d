// The pixel filter types (filters/registry.cpp): adding one is a line there.
#pragma once
#include "params/registry.h"

namespace musa {

class PixelFilter;
const Registry<const PixelFilter> &filterRegistry();

/// A camera's "filter" (or Mitsuba's "rfilter"): a type name with its defaults, or an
/// object with a "type" and the filter's keys. The box of one pixel when absent.
PixelFilter readPixelFilter(const Props &camera, LoadContext &ctx);

}  // namespace musa
