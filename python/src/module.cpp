// musa._musa: the compiled half of the Python package (python/musa/ is the other). A thin
// client of the render-job API (job/job.h), as the command line is: the same loading, the
// same settings, the same renderer, so an image from Python is the command line's bit for
// bit. Python never runs in the render path: a render runs on a worker thread with the
// GIL released, while the calling thread waits, checks for Ctrl-C (PyErr_CheckSignals,
// which only the main thread may call) and calls the progress callback after each pass.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/function.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include "core/image.h"
#include "job/denoising.h"
#include "job/job.h"
#include "job/merge.h"
#include "preview/preview_server.h"
#include "render/renderer.h"
#include <cstdio>
#include <filesystem>
#include "render/gbuffer.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using ImageArray = nb::ndarray<nb::numpy, float, nb::shape<-1, -1, 3>, nb::c_contig>;
using PlaneArray = nb::ndarray<nb::numpy, float, nb::shape<-1, -1>, nb::c_contig>;
using InputArray = nb::ndarray<const float, nb::shape<-1, -1, 3>, nb::c_contig, nb::device::cpu>;

/// A float32 numpy array of `shape` owning `n` values that fill(data) writes.
template <class Array, class Fill>
Array ownedArray(size_t n, std::initializer_list<size_t> shape, Fill fill) {
    float *data = new float[n];
    fill(data);
    nb::capsule owner(data, [](void *p) noexcept { delete[] static_cast<float *>(p); });
    return Array(data, shape, owner);
}

/// A float32 (height, width, 3) array holding a copy of the image.
ImageArray toArray(const musa::Image &img) {
    const size_t h = size_t(img.height()), w = size_t(img.width());
    return ownedArray<ImageArray>(h * w * 3, {h, w, 3}, [&](float *d) {
        for (size_t i = 0; i < img.pixels().size(); ++i) {
            const musa::Color3 &c = img.pixels()[i];
            d[3 * i] = c.r, d[3 * i + 1] = c.g, d[3 * i + 2] = c.b;
        }
    });
}

/// The first channel of an image as a float32 (height, width) array.
PlaneArray toPlane(const musa::Image &img) {
    const size_t h = size_t(img.height()), w = size_t(img.width());
    return ownedArray<PlaneArray>(h * w, {h, w}, [&](float *d) {
        for (size_t i = 0; i < img.pixels().size(); ++i) d[i] = img.pixels()[i].r;
    });
}

musa::Image fromArray(const InputArray &a) {
    if (a.shape(0) == 0 || a.shape(1) == 0) throw std::invalid_argument("expected an image of at least 1x1 pixels");
    musa::Image img(int(a.shape(1)), int(a.shape(0)));
    const float *d = a.data();
    for (size_t i = 0; i < img.pixels().size(); ++i) img.pixels()[i] = musa::Color3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
    return img;
}

/// A loaded scene: immutable, rendered by as many jobs as asked, one at a time (the
/// integrator prepares itself for each render).
class PyScene {
public:
    PyScene(musa::Job job)
        : scene_(job.sharedScene()), integrator_(job.integrator()), hash_(job.sceneHash()), name_(job.sceneName()) {}

    int width() const { return scene_->camera.width(); }
    int height() const { return scene_->camera.height(); }
    int spp() const { return scene_->sampler->samplesPerPixel(); }
    const std::string &name() const { return name_; }
    const std::string &hash() const { return hash_; }
    std::vector<std::string> warnings() const { return scene_->warnings; }
    std::vector<std::string> files() const { return scene_->files; }

    /// Renders; returns the colour and, when asked, the auxiliary outputs, with the
    /// render's statistics.
    nb::dict render(std::optional<int> spp, std::optional<long long> seed, std::optional<int> threads,
                    std::optional<std::pair<int, int>> resolution, std::optional<std::tuple<int, int, int, int>> crop,
                    std::optional<nb::callable> progress, bool aovs, std::optional<std::string> denoise,
                    std::optional<std::pair<int, int>> samples, std::vector<std::string> outputs,
                    std::optional<std::string> preview, bool batched) {
        std::lock_guard<std::mutex> one(*renderMutex_);
        musa::Job job = musa::Job::fromScene(scene_, integrator_, hash_, name_);
        musa::RenderOverrides &o = job.overrides();
        if (spp) o.spp = *spp;
        if (seed) o.seed = *seed;
        if (resolution) {
            o.width = resolution->first;
            o.height = resolution->second;
        }
        if (crop) {
            o.crop = true;
            std::tie(o.cropX0, o.cropY0, o.cropX1, o.cropY1) = *crop;
        }
        if (samples) {
            if (samples->second <= 0) throw std::invalid_argument("samples: expected (a, b) with 0 <= a < b <= spp");
            std::tie(o.sampleBegin, o.sampleEnd) = *samples;
        }
        for (const auto &path : outputs)
            if (!musa::isWritableImageExtension(musa::fileExtension(path)))
                throw std::invalid_argument("output " + path + ": unknown image format (expected .exr, .png, .jpg, .hdr or .pfm)");
        std::atomic<bool> cancel{false};
        musa::RenderControls &c = job.controls();
        c.threads = threads.value_or(0);
        c.quiet = true;
        c.batched = batched;
        c.cancel = &cancel;
        musa::RenderSettings settings = job.settings();  // checks the values before the render starts
        // The browser preview: its stop button stops the render as Ctrl-C does.
        std::unique_ptr<musa::LiveRender> live;
        std::unique_ptr<musa::PreviewServer> server;
        if (preview) {
            live = std::make_unique<musa::LiveRender>(*scene_, settings,
                                                      std::filesystem::path(name_).filename().string());
            server = std::make_unique<musa::PreviewServer>(
                *live, musa::parsePreviewAddress(*preview, "preview"), &cancel);
            std::fprintf(stderr, "preview: %s\n", server->url().c_str());
        }
        std::optional<musa::Denoiser> denoiser;
        if (denoise) {
            denoiser = musa::parseDenoiser(*denoise);
            musa::checkDenoiser(*denoiser);
        }

        // The worker hands each pass's report over and waits for the caller's answer, so a
        // callback that returns False stops the render at that pass's end.
        std::mutex m;
        std::condition_variable cv;
        bool done = false, pending = false, answered = false, keepGoing = true;
        musa::PassReport report;
        musa::RenderStats stats;
        std::exception_ptr failure;
        std::thread worker([&] {
            try {
                stats = job.render([&](const musa::Film &film, const musa::PassReport &r) {
                    if (live) live->update(film, r);
                    if (!progress) return true;
                    std::unique_lock<std::mutex> lock(m);
                    report = r;
                    pending = true;
                    answered = false;
                    cv.notify_all();
                    cv.wait(lock, [&] { return answered; });
                    return keepGoing;
                });
            } catch (...) {
                failure = std::current_exception();
            }
            std::lock_guard<std::mutex> lock(m);
            done = true;
            cv.notify_all();
        });
        bool interrupted = false;
        std::optional<nb::python_error> callbackError;
        for (;;) {
            bool havePass = false, finished = false;
            musa::PassReport r;
            {
                nb::gil_scoped_release release;
                std::unique_lock<std::mutex> lock(m);
                cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done || pending; });
                havePass = pending;
                finished = done;
                r = report;
            }
            if (!interrupted && PyErr_CheckSignals() != 0) {  // Ctrl-C: the tiles in flight finish, no new one starts
                interrupted = true;
                cancel = true;
            }
            if (havePass) {
                bool go = !interrupted && !callbackError;
                if (go) {
                    try {
                        nb::object res = (*progress)(r.sppDone, r.sppTotal, r.elapsed);
                        go = res.is_none() || nb::cast<bool>(res);
                    } catch (nb::python_error &e) {
                        callbackError.emplace(std::move(e));
                        go = false;
                    }
                }
                std::lock_guard<std::mutex> lock(m);
                keepGoing = go;
                pending = false;
                answered = true;
                cv.notify_all();
            }
            if (finished) break;
        }
        {
            nb::gil_scoped_release release;
            worker.join();
        }
        if (live) live->finish(job.film(), stats.interrupted);
        if (interrupted) throw nb::python_error();  // the KeyboardInterrupt PyErr_CheckSignals raised
        if (callbackError) throw std::move(*callbackError);
        if (failure) std::rethrow_exception(failure);

        if (!outputs.empty()) {
            nb::gil_scoped_release release;
            job.write(outputs);
        }
        nb::dict out;
        const musa::Film &film = job.film();
        out["color"] = toArray(film.image());
        if (denoiser && film.minCount() > 0) {
            musa::Denoised d;
            {
                nb::gil_scoped_release release;
                d = musa::denoiseFilm(*scene_, settings, film, *denoiser);
            }
            out["denoised"] = toArray(d.image);
            out["denoiser"] = d.method;
            if (aovs) {
                out["albedo"] = toArray(d.features.albedo);
                out["normal"] = toArray(d.features.normal);
                out["depth"] = toPlane(d.features.depth);
                out["variance"] = toArray(d.variance);
            }
        } else if (aovs) {
            musa::GBuffer g;
            {
                nb::gil_scoped_release release;
                g = musa::renderGBuffer(*scene_, settings, film.x0(), film.y0(), film.width(), film.height(),
                                        musa::kFeatureSpp);
            }
            out["albedo"] = toArray(g.albedo);
            out["normal"] = toArray(g.normal);
            out["depth"] = toPlane(g.depth);
            out["variance"] = toArray(film.varianceOfMean());
        }
        nb::dict st;
        st["spp"] = settings.spp;
        st["spp_done"] = film.minCount();
        st["spp_max"] = film.maxCount();
        st["seed"] = settings.seed;
        musa::RenderRecord rec = job.record();
        st["sample_range"] = std::make_pair(rec.sampleBegin, rec.end());
        st["seconds"] = stats.seconds;
        st["samples"] = stats.samples;
        st["rays"] = stats.rays;
        st["passes"] = stats.passes;
        st["batched"] = stats.batched;
        st["invalid_samples"] = stats.invalidSamples;
        st["interrupted"] = stats.interrupted;
        if (server) st["preview_url"] = server->url();
        out["stats"] = st;
        return out;
    }

private:
    std::shared_ptr<const musa::Scene> scene_;
    std::shared_ptr<const musa::Integrator> integrator_;
    std::string hash_, name_;
    std::unique_ptr<std::mutex> renderMutex_ = std::make_unique<std::mutex>();
};

/// What a part of a render says of itself (job/merge.h).
nb::dict recordDict(const musa::RenderPart &p) {
    nb::dict d;
    d["scene_hash"] = p.record.sceneHash;
    d["seed"] = p.record.seed;
    d["spp"] = p.record.targetSpp;
    d["samples"] = std::make_pair(p.record.sampleBegin, p.record.end());
    d["resolution"] = std::make_pair(p.record.fullWidth, p.record.fullHeight);
    d["window"] = std::make_tuple(p.film.x0(), p.film.y0(), p.film.x0() + p.film.width(), p.film.y0() + p.film.height());
    d["finished"] = p.finished();
    d["spp_done"] = p.film.minCount();
    return d;
}

musa::LoadOptions loadOptions(bool allowUnknownKeys, std::map<std::string, std::string> parameters = {}) {
    musa::LoadOptions lo;
    lo.printWarnings = false;  // (the Python side shows Scene.warnings)
    lo.allowUnknownKeys = allowUnknownKeys;
    lo.parameters = std::move(parameters);
    return lo;
}

}  // namespace

NB_MODULE(_musa, m) {
    m.doc() = "The compiled core of musa (use the musa package, not this module).";
    nb::exception<musa::SceneError>(m, "SceneErrorBase", PyExc_ValueError);
    m.attr("version") = MUSA_VERSION;

    nb::class_<PyScene>(m, "Scene")
        .def_prop_ro("width", &PyScene::width)
        .def_prop_ro("height", &PyScene::height)
        .def_prop_ro("spp", &PyScene::spp)
        .def_prop_ro("name", &PyScene::name)
        .def_prop_ro("hash", &PyScene::hash)
        .def_prop_ro("warnings", &PyScene::warnings)
        .def_prop_ro("files", &PyScene::files)
        .def("render", &PyScene::render, "spp"_a.none(), "seed"_a.none(), "threads"_a.none(), "resolution"_a.none(),
             "crop"_a.none(), "progress"_a.none(), "aovs"_a = false, "denoise"_a.none() = nb::none(),
             "samples"_a.none() = nb::none(), "outputs"_a = std::vector<std::string>(),
             "preview"_a.none() = nb::none(), "batched"_a = true);

    m.def(
        "load_file",
        [](const std::string &path, bool allowUnknownKeys, std::map<std::string, std::string> parameters) {
            nb::gil_scoped_release release;
            return PyScene(musa::Job::fromFile(path, loadOptions(allowUnknownKeys, std::move(parameters))));
        },
        "path"_a, "allow_unknown_keys"_a = false, "parameters"_a = std::map<std::string, std::string>());
    m.def(
        "load_text",
        [](const std::string &text, const std::string &filename, bool allowUnknownKeys) {
            nb::gil_scoped_release release;
            return PyScene(musa::Job::fromText(text, filename, loadOptions(allowUnknownKeys)));
        },
        "text"_a, "filename"_a, "allow_unknown_keys"_a = false);
    m.def(
        "json_text",
        [](const std::string &path) {
            // The loader's own reading: comments allowed, errors located.
            std::string text = musa::readSceneFile(path);
            try {
                return nlohmann::json::parse(text, nullptr, true, true).dump();
            } catch (const nlohmann::json::exception &e) {
                throw musa::SceneError(path + ": " + e.what());
            }
        },
        "path"_a);
    m.def(
        "merge",
        [](const std::vector<std::string> &paths, const std::vector<std::string> &outputs) {
            musa::RenderPart merged;
            {
                nb::gil_scoped_release release;
                std::vector<musa::RenderPart> parts;
                for (const auto &p : paths) parts.push_back(musa::readRenderPart(p));
                merged = musa::mergeParts(std::move(parts));
                merged.film.write(outputs, merged.record, 0);
            }
            return std::make_pair(toArray(merged.film.image()), recordDict(merged));
        },
        "paths"_a, "outputs"_a);
    nb::class_<musa::PartMerger>(m, "Merger")
        .def(nb::init<int>(), "origin"_a = 0)
        .def(
            "add",
            [](musa::PartMerger &merger, const std::string &path) {
                nb::gil_scoped_release release;
                merger.add(musa::readRenderPart(path));
            },
            "path"_a)
        .def_prop_ro("run_end", &musa::PartMerger::runEnd)
        .def_prop_ro("pending", &musa::PartMerger::pending)
        .def(
            "info",
            [](const musa::PartMerger &merger) -> std::optional<nb::dict> {
                if (!merger.run()) return std::nullopt;
                return recordDict(*merger.run());
            })
        .def(
            "image",
            [](const musa::PartMerger &merger) -> std::optional<ImageArray> {
                if (!merger.run()) return std::nullopt;
                return toArray(merger.run()->film.image());
            })
        .def(
            "write",
            [](const musa::PartMerger &merger, const std::vector<std::string> &outputs) {
                if (!merger.run()) throw std::invalid_argument("merge: nothing merged yet");
                nb::gil_scoped_release release;
                merger.run()->film.write(outputs, merger.run()->record, 0);
            },
            "outputs"_a);
    m.def(
        "pass_plan",
        [](int begin, int end) {
            if (begin < 0 || begin >= end) throw std::invalid_argument("pass_plan: expected 0 <= begin < end");
            std::vector<std::pair<int, int>> passes;
            for (uint32_t s = uint32_t(begin); s < uint32_t(end);) {
                uint32_t e = std::min(uint32_t(end), musa::passEnd(s));
                passes.emplace_back(int(s), int(e));
                s = e;
            }
            return passes;
        },
        "begin"_a, "end"_a);
    m.def(
        "part_info",
        [](const std::string &path) {
            musa::RenderPart p;
            {
                nb::gil_scoped_release release;
                p = musa::readRenderPart(path);
            }
            return recordDict(p);
        },
        "path"_a);
    m.def(
        "read", [](const std::string &path) { return toArray(musa::Image::read(path)); }, "path"_a);
    m.def(
        "write", [](const std::string &path, const InputArray &a, float exposure) { fromArray(a).write(path, exposure); },
        "path"_a, "array"_a, "exposure"_a = 0.0f);
}
