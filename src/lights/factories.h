// Light factories: lights written as entries of "surfaces" (the darts exporter's point,
// spot and sun lights, placed by the entry's transform) and backgrounds (environment
// maps). Listed in lights/registry.cpp.
#pragma once
#include "core/transform.h"
#include "lights/light.h"
#include "params/props.h"

namespace musa {

class LoadContext;

LightPtr createPointLight(const Props &p, LoadContext &ctx, const Transform &xf);
LightPtr createSpotLight(const Props &p, LoadContext &ctx, const Transform &xf);
LightPtr createSunLight(const Props &p, LoadContext &ctx, const Transform &xf);
/// An environment map object: {"type": "envmap", "filename", "scale", "transform" or
/// "mapping", "portals"}, and what darts' exporter adds from Blender's Environment
/// Texture node ("output": "color", "interpolation", "raw").
LightPtr createEnvironmentMap(const Props &p, LoadContext &ctx);

}  // namespace musa
