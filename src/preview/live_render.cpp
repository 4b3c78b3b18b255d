#include "preview/live_render.h"
#include <chrono>
#include "render/denoise.h"

namespace musa {

double LiveStatus::etaSeconds() const {
    if (sppDone == 0 || elapsed <= 0) return -1;
    if (sppDone >= sppTotal) return 0;
    return elapsed * double(sppTotal - sppDone) / double(sppDone);
}

std::string LiveStatus::stateName() const {
    switch (state) {
        case State::Starting: return "starting";
        case State::Rendering: return "rendering";
        case State::Done: return "done";
        case State::Stopped: return "stopped";
    }
    return "?";
}

LiveRender::LiveRender(const Scene &scene, const RenderSettings &s, std::string name) : scene_(scene), settings_(s) {
    settings_.onPass = nullptr;
    settings_.checkpoint = nullptr;
    settings_.cancel = nullptr;  // the watchers' own work is not the render's to stop
    settings_.quiet = true;
    settings_.threads = 1;  // the watchers' work (features, denoising) beside the render, not instead of it
    status_.scene = std::move(name);
}

void LiveRender::update(const Film &film, const PassReport &r) { publish(film, LiveStatus::State::Rendering, &r); }

void LiveRender::finish(const Film &film, bool stopped) {
    publish(film, stopped ? LiveStatus::State::Stopped : LiveStatus::State::Done, nullptr);
}

void LiveRender::publish(const Film &film, LiveStatus::State state, const PassReport *r) {
    auto copy = std::make_shared<const Film>(film);  // (outside the lock: watchers keep reading)
    std::lock_guard<std::mutex> lock(mutex_);
    film_ = std::move(copy);
    status_.width = film.width();
    status_.height = film.height();
    if (r) {
        status_.sppDone = r->sppDone;
        status_.sppTotal = r->sppTotal;
        status_.pass = r->pass;
        status_.elapsed = r->elapsed;
        status_.samples = r->samples;
        status_.rays = r->rays;
    }
    status_.state = state;
    ++status_.version;
    changed_.notify_all();
}

LiveStatus LiveRender::status() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_;
}

LiveStatus LiveRender::waitPast(uint64_t version, double seconds) const {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, std::chrono::duration<double>(seconds), [&] { return status_.version > version; });
    return status_;
}

bool LiveRender::parseOutput(const std::string &name, Output &out) {
    static const std::pair<const char *, Output> names[] = {{"color", Output::Color},
                                                            {"variance", Output::Variance},
                                                            {"albedo", Output::Albedo},
                                                            {"normal", Output::Normal},
                                                            {"denoised", Output::Denoised}};
    for (const auto &[n, o] : names)
        if (name == n) {
            out = o;
            return true;
        }
    return false;
}

Image LiveRender::image(Output what) {
    std::shared_ptr<const Film> film;
    uint64_t version;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        film = film_;
        version = status_.version;
    }
    if (!film) return Image();
    if (what == Output::Color) return film->image();
    if (what == Output::Variance) return film->varianceOfMean();

    std::lock_guard<std::mutex> one(featuresMutex_);
    if (!features_)
        features_ = std::make_shared<const GBuffer>(
            renderGBuffer(scene_, settings_, film->x0(), film->y0(), film->width(), film->height(), kFeatureSpp));
    if (what == Output::Albedo) return features_->albedo;
    if (what == Output::Normal) {
        Image n = features_->normal;  // [-1, 1] shown as [0, 1]
        for (Color3 &c : n.pixels()) c = c * 0.5f + Color3(0.5f);
        return n;
    }
    if (denoisedVersion_ != version) {
        Image color = film->image(), variance = film->varianceOfMean();
        DenoiseInput in;
        in.color = &color;
        in.colorVar = &variance;
        in.albedo = &features_->albedo;
        in.albedoVar = &features_->albedoVar;
        in.normal = &features_->normal;
        in.normalVar = &features_->normalVar;
        DenoiseOptions opts;
        opts.threads = 1;
        denoised_ = denoise(in, opts);
        denoisedVersion_ = version;
    }
    return denoised_;
}

}  // namespace musa
