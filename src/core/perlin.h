// Gradient (improved Perlin) noise in 3D, and the sums of octaves built on it.
#pragma once
#include "core/vector.h"

namespace musa {

/// Improved Perlin noise (Perlin 2002), in [-1, 1], zero at integer lattice points.
float perlinNoise(const Vec3f &p);

/// Sum of |noise| over octaves, each twice the frequency and half the weight
/// (Perlin's turbulence, as used by the marble texture).
float turbulence(const Vec3f &p, int octaves = 7);

/// Fractional Brownian motion: signed octave sum with the given gain and lacunarity.
float fbm(const Vec3f &p, int octaves, float gain = 0.5f, float lacunarity = 2.0f);

}  // namespace musa
