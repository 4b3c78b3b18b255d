// Denoising a finished render, as every front end asks for it: the feature pass on the
// render's own settings, then musa's own filter (render/denoise.h) or Intel Open Image
// Denoise (render/oidn.h).
#pragma once
#include <atomic>
#include <string>
#include "core/image.h"
#include "render/gbuffer.h"
#include "render/render_settings.h"

namespace musa {

class Film;
class Scene;

/// "musa" (the feature-guided non-local means), "oidn" (Open Image Denoise, an error when
/// it does not load) or "auto" (Open Image Denoise when it loads, else musa's).
enum class Denoiser { Musa, Oidn, Auto };
/// The denoiser a name asks for; std::invalid_argument for another name.
Denoiser parseDenoiser(const std::string &name);
/// A one-line error now (before a render starts) if `d` needs a library that is missing.
void checkDenoiser(Denoiser d);

struct Denoised {
    Image image;
    GBuffer features;
    Image variance;       ///< of each pixel's mean
    std::string method;   ///< which denoiser ran: "musa" or "oidn"
};

/// The feature pass (kFeatureSpp samples per pixel) and the denoiser over `film`, a render
/// of `scene` with settings `s` (their threads and cancel flag too). Throws
/// std::runtime_error("denoising interrupted") when cancelled.
Denoised denoiseFilm(const Scene &scene, const RenderSettings &s, const Film &film, Denoiser d);

}  // namespace musa
