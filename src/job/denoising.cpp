#include "job/denoising.h"
#include <stdexcept>
#include "core/resources.h"
#include "render/denoise.h"
#include "render/film.h"
#include "render/oidn.h"

namespace musa {

Denoiser parseDenoiser(const std::string &name) {
    if (name == "musa") return Denoiser::Musa;
    if (name == "oidn") return Denoiser::Oidn;
    if (name == "auto") return Denoiser::Auto;
    throw std::invalid_argument("unknown denoiser \"" + name + "\" (expected musa, oidn or auto)");
}

void checkDenoiser(Denoiser d) {
    std::string why;
    if (d == Denoiser::Oidn && !oidnAvailable(&why)) throw std::runtime_error(why);
}

Denoised denoiseFilm(const Scene &scene, const RenderSettings &s, const Film &film, Denoiser d) {
    bool oidn = d == Denoiser::Oidn || (d == Denoiser::Auto && oidnAvailable());
    // the filter's planes (musa's), the feature images, and the mean and variance images
    checkMemory(uint64_t(film.pixelCount()) * ((oidn ? 3 * sizeof(Color3) : kDenoiseBytesPerPixel) + 6 * sizeof(Color3)),
                "denoising a " + std::to_string(film.width()) + "x" + std::to_string(film.height()) + " image");
    Denoised out;
    out.features = renderGBuffer(scene, s, film.x0(), film.y0(), film.width(), film.height(), kFeatureSpp);
    if (s.cancel && s.cancel->load()) throw std::runtime_error("denoising interrupted");
    Image color = film.image();
    out.variance = film.varianceOfMean();
    const GBuffer &g = out.features;
    if (oidn) {
        OidnOptions o;
        o.threads = s.threads;
        o.cancel = s.cancel;
        out.image = oidnDenoise(color, g.albedo, g.normal, o);
        out.method = "oidn";
    } else {
        DenoiseInput in{&color, &out.variance, &g.albedo, &g.albedoVar, &g.normal, &g.normalVar};
        DenoiseOptions o;
        o.threads = s.threads;
        out.image = denoise(in, o);
        out.method = "musa";
    }
    return out;
}

}  // namespace musa
