// "surfaces" entries of a scene: sphere, quad, triangle, mesh, group.
#pragma once
#include <vector>
#include "lights/light.h"
#include "params/props.h"
#include "params/registry.h"
#include "shapes/shape.h"

namespace musa {

class SceneBuilder;

/// What "surfaces" entries produce: shapes, and lights that are not shapes (point,
/// spot and sun lights of the darts exporter).
struct SurfaceOutput {
    std::vector<ShapeBuildPtr> shapes;  ///< still mutable: the loader sets materials and media
    std::vector<LightPtr> lights;
};

/// Reads one surface (a group yields several shapes), placed by `parent` and using
/// `inherited` when it names no material itself.
void loadSurface(const Props &p, SceneBuilder &ctx, const Transform &parent, MaterialPtr inherited,
                 SurfaceOutput &out);

/// Counts the "mesh" surfaces naming each OBJ file, anywhere in `surfaces` (groups and
/// boundaries included), into ctx.meshFileUses; before the surfaces are read.
void countMeshFiles(const Props &root, SceneBuilder &ctx);

/// The shape types of "surfaces" entries (lights that are entries too are in
/// lightRegistry()). Their factories are called by loadSurface alone, with its
/// SceneBuilder as the context.
using SurfaceRegistry = Registry<SurfaceOutput, const Transform &, MaterialPtr>;
const SurfaceRegistry &surfaceRegistry();

}  // namespace musa
