// A feature-guided non-local-means denoiser (after Rousselle, Manzi and Zwicker 2013,
// "Robust denoising using feature and color information"), run on the finished image.
//
// - The image is first divided by the albedo feature ("demodulated"), so texture detail
//   is not filtered at all, and multiplied back at the end.
// - Each pixel becomes a weighted mean of the pixels in a (2r+1)^2 window. A neighbour's
//   weight is the smallest of three:
//   - colour: a patch distance of the demodulated image, normalised by the pixels'
//     variances (averaged over 3x3 pixels), so differences the noise explains are
//     ignored and real edges are kept;
//   - albedo and normal: per-pixel distances, normalised by the features' variances.
// - Unbiased it is not: a denoised image trades a little blur for far less noise.
//   The renderer keeps its raw output beside it.
#pragma once
#include <cstdint>
#include "core/image.h"

namespace musa {

struct DenoiseInput {
    const Image *color = nullptr, *colorVar = nullptr;    ///< mean radiance, variance of the mean
    const Image *albedo = nullptr, *albedoVar = nullptr;  ///< features (GBuffer), same size
    const Image *normal = nullptr, *normalVar = nullptr;
};

struct DenoiseOptions {
    int radius = 10;         ///< search window half-size r
    int patch = 3;           ///< colour patch half-size f
    float kColor = 0.45f;    ///< colour tolerance (larger: more smoothing)
    float kFeature = 0.6f;   ///< feature tolerance
    float tau = 1e-3f;       ///< smallest feature variance assumed
    /// The colour variance is averaged over a (2v+1)^2 box before use: a pixel's variance
    /// estimated from a few samples is itself noisy (from 2 samples, often near 0, which
    /// left that pixel unfiltered).
    int varianceRadius = 1;
    int threads = 0;         ///< 0: all cores
};

/// Working memory of denoise() per pixel, in bytes (about).
constexpr uint64_t kDenoiseBytesPerPixel = 160;

/// The denoised image; throws std::invalid_argument if the inputs differ in size.
Image denoise(const DenoiseInput &in, const DenoiseOptions &opts = {});

}  // namespace musa
