// Factories of the built-in integrators (listed in integrators/registry.cpp).
#pragma once
#include "integrators/integrator.h"
#include "params/props.h"

namespace musa {

class LoadContext;

/// Settings shared by the path tracers.
struct PathSettings {
    int maxBounces = 64;  ///< surface bounces; darts: 1 = direct lighting only
    int maxMediumBounces = 1 << 20;  ///< scattering events in media (Russian roulette ends walks)
    int rrDepth = 5;      ///< Russian roulette from this bounce on (a huge value turns it off)
};
/// Reads "max_bounces" (default 64), "max_medium_bounces" (default unlimited),
/// "russian_roulette" (bool, default true) and "rr_depth".
PathSettings readPathSettings(const Props &p);

IntegratorPtr createNormalsIntegrator(const Props &p, LoadContext &ctx);
IntegratorPtr createAOIntegrator(const Props &p, LoadContext &ctx);
IntegratorPtr createPathMatsIntegrator(const Props &p, LoadContext &ctx);
IntegratorPtr createPathNeeIntegrator(const Props &p, LoadContext &ctx);
IntegratorPtr createPathMisIntegrator(const Props &p, LoadContext &ctx);
IntegratorPtr createPathMixtureIntegrator(const Props &p, LoadContext &ctx);

}  // namespace musa
