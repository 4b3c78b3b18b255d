// Reads a darts-style JSON scene file into a render-ready Scene.
#pragma once
#include <map>
#include <memory>
#include <string>
#include "params/props.h"
#include "scene/loaded_scene.h"

namespace musa {

struct LoadOptions {
    bool printWarnings = true;      ///< warnings also go to stderr
    bool allowUnknownKeys = false;  ///< unknown keys are warnings (and ignored), not errors
    /// A Mitsuba XML scene's $parameters (-D name=value), over its <default>s.
    std::map<std::string, std::string> parameters = {};
};

/// A scene file's bytes; SceneError naming the file if it is missing, a folder or unreadable.
std::string readSceneFile(const std::string &path);
/// Throws SceneError with a one-line "file:line:col: path: message" on any problem.
LoadedScene loadScene(const std::string &path, const LoadOptions &opts = {});
/// Same, from text; `filename` is used in messages and its folder for relative paths.
LoadedScene loadSceneFromString(const std::string &text, const std::string &filename, const LoadOptions &opts = {});

}  // namespace musa
