// Lights written as entries of "surfaces" (the darts exporter's point, spot and sun lights).
#pragma once
#include "core/transform.h"
#include "lights/light.h"
#include "scene/props.h"

namespace musa {

class LoadContext;

LightPtr createPointLight(const Props &p, LoadContext &ctx, const Transform &xf);
LightPtr createSpotLight(const Props &p, LoadContext &ctx, const Transform &xf);
LightPtr createSunLight(const Props &p, LoadContext &ctx, const Transform &xf);

}  // namespace musa
