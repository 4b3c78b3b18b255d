// The render-job API: what the command line, and any other front end, drives a render
// through. A Job holds one loaded scene (which nothing changes afterwards), the settings
// of its render and the film the render fills.
//
//     musa::Job job = musa::Job::fromFile("scenes/cornell_box.json");
//     job.overrides().spp = 64;                        // else the scene file's
//     job.render([](const musa::Film &film, const musa::PassReport &r) {
//         std::printf("%u of %u spp\n", r.sppDone, r.sppTotal);
//         return true;                                 // false stops after this pass
//     });
//     job.write(outputs);                              // out.exr, out.png: each atomically
//
// Settings: job.settings() is the scene file's merged with overrides() and a resumed
// checkpoint (mergeSettings, job/settings.h, says the precedence). resume() continues a
// checkpoint (an EXR a render wrote) to the spp asked for, bit for bit as if never
// stopped; part() is the film with its record, which mergeParts (job/merge.h) adds to the
// other parts of a render split by sample ranges.
// Errors are exceptions whose message is one line (a SceneError names file:line:col).
#pragma once
#include <memory>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include "job/merge.h"
#include "job/settings.h"
#include "loader/loader.h"
#include "render/film.h"
#include "render/renderer.h"

namespace musa {

class Job {
public:
    /// Loads a scene file (darts JSON).
    static Job fromFile(const std::string &path, const LoadOptions &opts = {});
    /// Loads a scene from its text; `filename` names it in errors and its folder resolves
    /// relative paths.
    static Job fromText(const std::string &text, const std::string &filename, const LoadOptions &opts = {});
    /// Loads a scene from an in-memory JSON value; relative paths resolve against
    /// `baseDir`, and errors name `name` (with lines of the value's own dump).
    static Job fromJson(const nlohmann::json &scene, const std::string &baseDir, const std::string &name = "scene.json",
                        const LoadOptions &opts = {});

    /// A job on a scene already loaded (a second render of it, say), rendered by
    /// `integrator`: `hash` as sceneHash().
    static Job fromScene(std::shared_ptr<const Scene> scene, std::shared_ptr<const Integrator> integrator,
                         const std::string &hash, const std::string &name);

    const Scene &scene() const { return *scene_; }
    const std::shared_ptr<const Scene> &sharedScene() const { return scene_; }
    /// The integrator that renders it (the scene file's, unless fromScene named another).
    const std::shared_ptr<const Integrator> &integrator() const { return integrator_; }
    /// FNV-1a of the scene text, as checkpoints record it.
    const std::string &sceneHash() const { return hash_; }
    const std::string &sceneName() const { return name_; }

    /// What the caller sets; unset fields take the scene's (or the checkpoint's).
    RenderOverrides &overrides() { return overrides_; }
    void setOverrides(const RenderOverrides &o) { overrides_ = o; }
    /// The threads, cancel flag, callbacks and checkpoint interval of the render.
    RenderControls &controls() { return controls_; }
    void setControls(const RenderControls &c) { controls_ = c; }
    /// The settings the next render() uses.
    RenderSettings settings() const;

    /// Continues the render saved in `checkpoint` (an EXR written by write()): its film,
    /// seed and record; a one-line error if it is of another scene, size or window, or
    /// has more samples than asked for.
    void resume(const std::string &checkpoint);
    /// The record of the checkpoint resume() read, or null.
    const RenderRecord *resumedRecord() const { return resumed_.get(); }

    /// Renders pass by pass until every pixel has the settings' spp, the cancel flag is
    /// set, or `onPass` returns false. The film keeps what was rendered either way.
    RenderStats render(std::function<bool(const Film &, const PassReport &)> onPass = {});

    const Film &film() const { return film_; }
    /// The render's mean image.
    Image image() const { return film_.image(); }
    /// The checkpoint record of this render (scene hash, seed, spp, size).
    RenderRecord record() const;
    /// Writes the film to every output (format by extension), each atomically; the EXRs
    /// keep the sums and counts a resume or merge needs. `exposure` applies to 8-bit ones.
    void write(const std::vector<std::string> &outputs, float exposure = 0) const;

    /// The film with its record, as a part of the render (job/merge.h).
    RenderPart part() const;

private:
    Job() = default;
    static Job load(const std::string &text, const std::string &filename, const LoadOptions &opts);
    std::shared_ptr<const Scene> scene_;
    std::shared_ptr<const Integrator> integrator_;
    std::string hash_, name_;
    RenderOverrides overrides_;
    RenderControls controls_;
    std::unique_ptr<RenderRecord> resumed_;  // the checkpoint's record, once resume() read it
    Film film_;
    bool filmReady_ = false;  // film_ is this render's (fresh or resumed)
};

}  // namespace musa
