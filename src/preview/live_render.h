// What a render shows while it runs: a copy of its film after each pass, with the pass's
// report, for the watchers of the render (the browser preview's server, the tev stream),
// which read it from threads of their own. The render thread only copies the film into it
// (update); every image a watcher asks for (the colour, the variance, the features, the
// denoised colour) is made on the watcher's thread, from that copy.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include "core/image.h"
#include "render/film.h"
#include "render/gbuffer.h"
#include "render/render_settings.h"

namespace musa {

class Scene;

struct LiveStatus {
    enum class State { Starting, Rendering, Done, Stopped };
    std::string scene;              ///< the scene file's name
    int width = 0, height = 0;      ///< the film's pixel window
    uint32_t sppDone = 0, sppTotal = 0;
    int pass = 0;
    double elapsed = 0;             ///< seconds since the render started
    uint64_t samples = 0, rays = 0; ///< taken and traced so far
    State state = State::Starting;
    uint64_t version = 0;           ///< grows with every update and at the end
    double etaSeconds() const;      ///< from the rate so far; negative: unknown
    std::string stateName() const;  ///< starting, rendering, done, stopped
};

class LiveRender {
public:
    /// A watcher of a render of `scene` (which outlives this) with settings `s`, named
    /// `name` (the scene file, as the page shows it).
    LiveRender(const Scene &scene, const RenderSettings &s, std::string name);

    /// After each pass (the render thread): copies the film.
    void update(const Film &film, const PassReport &r);
    /// When the render has ended, finished or stopped, with its film (a stopped render
    /// keeps the tiles of its last pass that were done, which no update saw).
    void finish(const Film &film, bool stopped);

    LiveStatus status() const;
    /// Blocks until the version is past `version` or `seconds` pass; the status then.
    LiveStatus waitPast(uint64_t version, double seconds) const;

    /// The outputs a watcher may show.
    enum class Output { Color, Variance, Albedo, Normal, Denoised };
    /// Output by name ("color", "variance", "albedo", "normal", "denoised"); false if none.
    static bool parseOutput(const std::string &name, Output &out);
    /// The image of `what` at the current version (empty before the first pass): the
    /// features (16 samples per pixel) are rendered once, on the first call that needs
    /// them; the denoised image once per version.
    Image image(Output what);

private:
    /// Keeps a copy of the film as the current one, with the pass's report if any.
    void publish(const Film &film, LiveStatus::State state, const PassReport *r);

    const Scene &scene_;
    RenderSettings settings_;
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    LiveStatus status_;
    std::shared_ptr<const Film> film_;  // the last pass's copy
    std::mutex featuresMutex_;          // one feature pass at a time
    std::shared_ptr<const GBuffer> features_;
    uint64_t denoisedVersion_ = UINT64_MAX;
    Image denoised_;
};

}  // namespace musa
