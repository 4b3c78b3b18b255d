// "surfaces" entries of a scene: sphere, quad, triangle, mesh, group.
#pragma once
#include <vector>
#include "scene/props.h"
#include "shapes/shape.h"

namespace musa {

class LoadContext;

/// Reads one surface (a group yields several shapes), placed by `parent` and using
/// `inherited` when it names no material itself.
void loadSurface(const Props &p, LoadContext &ctx, const Transform &parent, MaterialPtr inherited,
                 std::vector<ShapePtr> &out);

/// The surface type names (for suggestions and docs).
const std::vector<std::string> &surfaceTypeNames();

}  // namespace musa
