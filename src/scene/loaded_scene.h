// What a scene file describes: the scene, and the integrator it asks to be rendered with.
// The scene does not own its integrator (another may render it; the renderer prepares a
// copy for each render), so the two travel side by side.
#pragma once
#include <memory>
#include "scene/scene.h"

namespace musa {

class Integrator;

struct LoadedScene {
    std::unique_ptr<Scene> scene;
    std::shared_ptr<const Integrator> integrator;  ///< the scene file's "integrator"
    /// The scene, as through a pointer to it.
    Scene &operator*() const { return *scene; }
    Scene *operator->() const { return scene.get(); }
};

}  // namespace musa
