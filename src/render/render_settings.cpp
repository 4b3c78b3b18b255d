#include "render/render_settings.h"
#include "cameras/camera.h"
#include "samplers/sampler.h"
#include "scene/scene.h"

namespace musa {

Camera renderCamera(const Scene &scene, const RenderSettings &s) {
    Camera cam = scene.camera;
    if (s.width > 0 && s.height > 0 && (s.width != cam.width() || s.height != cam.height()))
        cam.setResolution(s.width, s.height);
    return cam;
}

std::unique_ptr<Sampler> renderSampler(const Scene &scene, const RenderSettings &s) {
    std::unique_ptr<Sampler> sampler = scene.sampler->clone();
    if (s.spp > 0) sampler->setSamplesPerPixel(s.spp);
    if (s.seed >= 0) sampler->setSeed(uint64_t(s.seed));
    return sampler;
}

}  // namespace musa
