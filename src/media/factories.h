// Reading media from scene files.
#pragma once
#include "media/medium.h"
#include "params/props.h"

namespace musa {

/// A homogeneous medium: "total"/"sigma_t"/"density" (sigma_t, colour, 1) with "albedo"
/// (colour, default albedoDefault; darts' isotropic phase function may carry it), or
/// "sigma_a" and "sigma_s"; "scale" (1); "phase_function": isotropic or {"type": "hg", "g"}.
MediumPtr createHomogeneousMedium(const Props &p, Color3 albedoDefault = Color3(1));
/// The coefficients of the keys above (at density 1 for a heterogeneous medium), scaled.
void readCoefficients(const Props &p, Color3 albedoDefault, Color3 &sigmaA, Color3 &sigmaS);
/// A heterogeneous medium: those coefficients scaled by a density grid, from a "filename"
/// (Mitsuba's .vol, or OpenVDB's .vdb with its "grid" name) or "resolution" [nx, ny, nz]
/// with "values" (x fastest), placed in
/// the box "bounds" (the file's, or [0,0,0] to [1,1,1]) moved by "transform".
MediumPtr createHeterogeneousMedium(const Props &p);
/// The Henyey-Greenstein g of a "phase_function" key (0 for isotropic).
float readPhaseG(const Props &p);

}  // namespace musa
