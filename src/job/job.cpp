#include "job/job.h"
#include <filesystem>
#include <stdexcept>
#include "cameras/camera.h"
#include "samplers/sampler.h"

namespace musa {

namespace {
/// FNV-1a 64-bit hash of bytes, as 16 hex digits.
std::string fnv1a(const std::string &bytes) {
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)h);
    return buf;
}
}  // namespace

std::string contentHash(const std::string &bytes) { return fnv1a(bytes); }

Job Job::load(const std::string &text, const std::string &filename, const LoadOptions &opts) {
    Job job;
    LoadedScene loaded = loadSceneFromString(text, filename, opts);
    job.scene_ = std::move(loaded.scene);
    job.integrator_ = std::move(loaded.integrator);
    job.hash_ = contentHash(text);  // of the very text that was loaded
    job.name_ = filename;
    return job;
}

Job Job::fromScene(std::shared_ptr<const Scene> scene, std::shared_ptr<const Integrator> integrator,
                   const std::string &hash, const std::string &name) {
    Job job;
    job.scene_ = std::move(scene);
    job.integrator_ = std::move(integrator);
    job.hash_ = hash;
    job.name_ = name;
    return job;
}

Job Job::fromFile(const std::string &path, const LoadOptions &opts) { return load(readSceneFile(path), path, opts); }

Job Job::fromText(const std::string &text, const std::string &filename, const LoadOptions &opts) {
    return load(text, filename, opts);
}

Job Job::fromJson(const nlohmann::json &scene, const std::string &baseDir, const std::string &name,
                  const LoadOptions &opts) {
    return load(scene.dump(2), (std::filesystem::path(baseDir) / name).string(), opts);
}

RenderSettings Job::settings() const { return mergeSettings(*scene_, overrides_, controls_, resumed_.get()); }

namespace {
RenderRecord recordOf(const RenderSettings &s, const std::string &hash) {
    RenderRecord r;
    r.sceneHash = hash;
    r.seed = uint64_t(s.seed);
    r.targetSpp = s.spp;
    r.sampleBegin = s.sampleBegin;
    r.sampleEnd = s.sampleEnd > 0 ? s.sampleEnd : s.spp;
    r.fullWidth = s.width;
    r.fullHeight = s.height;
    return r;
}
}  // namespace

RenderRecord Job::record() const { return recordOf(settings(), hash_); }

void Job::resume(const std::string &path) {
    RenderRecord was;
    Film film = Film::readCheckpoint(path, was);
    auto mismatch = [&](const std::string &what) { throw std::runtime_error("--resume " + path + ": " + what); };
    const RenderSettings settingsNow = mergeSettings(*scene_, overrides_, controls_, &was);
    const RenderRecord now = recordOf(settingsNow, hash_);
    if (was.sceneHash != now.sceneHash) mismatch("it was rendered from a different scene file");
    if (was.fullWidth != now.fullWidth || was.fullHeight != now.fullHeight)
        mismatch("it is " + std::to_string(was.fullWidth) + "x" + std::to_string(was.fullHeight) + ", the camera now " +
                 std::to_string(now.fullWidth) + "x" + std::to_string(now.fullHeight));
    Film window = makeFilm(*scene_, settingsNow);
    if (window.x0() != film.x0() || window.y0() != film.y0() || window.width() != film.width() ||
        window.height() != film.height())
        mismatch("its pixel window differs from this render's (same --crop needed)");
    if (overrides_.seed >= 0 && uint64_t(overrides_.seed) != was.seed)
        mismatch("it was rendered with seed " + std::to_string(was.seed) + ", not " + std::to_string(overrides_.seed));
    if ((was.partial() || now.partial()) &&
        (was.sampleBegin != now.sampleBegin || was.end() != now.end() || was.targetSpp != now.targetSpp))
        mismatch("it holds samples " + std::to_string(was.sampleBegin) + ":" + std::to_string(was.end()) + " of " +
                 std::to_string(was.targetSpp) + " spp, this render " + std::to_string(now.sampleBegin) + ":" +
                 std::to_string(now.end()) + " of " + std::to_string(now.targetSpp) + " (the same --samples and --spp are needed)");
    if (film.maxCount() > uint32_t(now.rangeSpp()))
        mismatch("it already has " + std::to_string(film.maxCount()) + " spp, more than the " +
                 std::to_string(now.rangeSpp()) + " asked for");
    resumed_ = std::make_unique<RenderRecord>(was);
    film_ = std::move(film);
    filmReady_ = true;
}

RenderStats Job::render(std::function<bool(const Film &, const PassReport &)> onPass) {
    RenderSettings s = settings();
    s.onPass = std::move(onPass);
    if (!filmReady_) {
        film_ = makeFilm(*scene_, s);
        filmReady_ = true;
    }
    RenderStats stats;
    musa::render(*scene_, *integrator_, s, film_, stats);
    return stats;
}

void Job::write(const std::vector<std::string> &outputs, float exposure) const {
    film_.write(outputs, record(), exposure);
}

RenderPart Job::part() const { return RenderPart{sceneName(), record(), film_}; }

}  // namespace musa
