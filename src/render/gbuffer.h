// Feature buffers for the denoiser: per pixel, the albedo and the shading normal of the
// first surface a camera ray reaches that is not a perfect mirror or glass, with their
// variances, from a few camera samples drawn by the render's own sampler (so a defocused
// or antialiased edge is blurred in the features as in the image).
#pragma once
#include "core/image.h"
#include "render/render_settings.h"

namespace musa {

class Scene;

struct GBuffer {
    Image albedo, albedoVar;  ///< mean directional albedo, and the variance of that mean
    Image normal, normalVar;  ///< mean world-space shading normal (xyz in rgb), and its variance
    /// Mean distance along the camera ray to the first surface it hits (whatever its
    /// material; 0 where the ray leaves the scene, as Mitsuba 3's depth output), in every
    /// channel.
    Image depth;
};

/// Camera samples per pixel of the denoiser's feature pass, whatever the render's count:
/// the render's first ones where it has more. (Features of one sample per pixel, as a
/// 1-spp render has, left the denoised image 2.6x further from the reference: MIS on the
/// denoise test's scene, relative MSE 0.0172 against 0.0066.)
constexpr int kFeatureSpp = 16;

/// Renders the features of the pixel window [x0, x0 + width) x [y0, y0 + height) with
/// `spp` samples per pixel. Where the scene's sampler has fewer, its pattern is laid out
/// for spp (so with cmj or zsobol, whose patterns depend on the count, even the first
/// samples are not the render's).
///
/// - Albedo: the reflectance the surface's BSDF gives for the viewing direction,
///   estimated from four stratified BSDF samples per camera sample.
/// - Mirrors and glass (delta-only materials) are followed, with their weight, to the
///   surface seen in them; medium boundaries are passed through.
/// - Emitters, and rays that leave the scene, have albedo 1 and normal 0.
/// - Through a participating medium, the medium's single-scattering albedo counts with
///   weight (1 - transmittance), the surface's with the transmittance, and the normal is
///   scaled by the transmittance (haze in front of a wall is mostly haze).
GBuffer renderGBuffer(const Scene &scene, int x0, int y0, int width, int height, int spp, int threads);
/// The same for a render with settings `s`: its camera (size), sampler (seed) and threads.
GBuffer renderGBuffer(const Scene &scene, const RenderSettings &s, int x0, int y0, int width, int height, int spp);

}  // namespace musa
