// "surfaces" entries of a scene: sphere, quad, triangle, mesh, group.
#pragma once
#include <vector>
#include "lights/light.h"
#include "scene/props.h"
#include "shapes/shape.h"

namespace musa {

class LoadContext;

/// What "surfaces" entries produce: shapes, and lights that are not shapes (point,
/// spot and sun lights of the darts exporter).
struct SurfaceOutput {
    std::vector<ShapePtr> shapes;
    std::vector<LightPtr> lights;
};

/// Reads one surface (a group yields several shapes), placed by `parent` and using
/// `inherited` when it names no material itself.
void loadSurface(const Props &p, LoadContext &ctx, const Transform &parent, MaterialPtr inherited,
                 SurfaceOutput &out);

/// Counts the "mesh" surfaces naming each OBJ file, anywhere in `surfaces` (groups and
/// boundaries included), into ctx.meshFileUses; before the surfaces are read.
void countMeshFiles(const Props &root, LoadContext &ctx);

/// The surface type names (for suggestions and docs).
const std::vector<std::string> &surfaceTypeNames();

}  // namespace musa
