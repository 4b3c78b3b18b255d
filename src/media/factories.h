// Reading media from scene files.
#pragma once
#include "media/medium.h"
#include "scene/props.h"

namespace musa {

/// A homogeneous medium: "total"/"sigma_t"/"density" (sigma_t, colour, 1) with "albedo"
/// (colour, default albedoDefault; darts' isotropic phase function may carry it), or
/// "sigma_a" and "sigma_s"; "scale" (1); "phase_function": isotropic or {"type": "hg", "g"}.
MediumPtr createHomogeneousMedium(const Props &p, Color3 albedoDefault = Color3(1));
/// A medium of any type from its "type" key (only "homogeneous" exists; the default).
MediumPtr createMedium(const Props &p);
/// The Henyey-Greenstein g of a "phase_function" key (0 for isotropic).
float readPhaseG(const Props &p);

}  // namespace musa
