#include "job/render_job.h"
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include "core/resources.h"
#include "render/denoise.h"
#include "render/gbuffer.h"
#include "render/progress.h"
#include "render/renderer.h"
#include "samplers/sampler.h"
#include "loader/loader.h"

namespace musa {

namespace {

/// "WxH" (n = 2; also "W,H") or "X0,Y0,X1,Y1" (n = 4) as non-negative integers of at most
/// six digits, with spaces allowed around each.
bool parseInts(const std::string &s, std::vector<long> &out, size_t n) {
    out.clear();
    size_t k = 0;
    auto skipSpaces = [&] {
        while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
    };
    for (size_t i = 0; i < n; ++i) {
        skipSpaces();
        if (i > 0) {
            char c = k < s.size() ? s[k] : '\0';
            if (!(c == ',' || (n == 2 && (c == 'x' || c == 'X')))) return false;
            ++k;
            skipSpaces();
        }
        size_t start = k;
        while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) ++k;
        if (k == start || k - start > 6) return false;
        out.push_back(std::stol(s.substr(start, k - start)));
    }
    skipSpaces();
    return k == s.size();
}

void report(const RenderStats &st, const Film &film, int spp, const std::vector<std::string> &outputs) {
    double t = std::max(st.seconds, 1e-9);
    std::fprintf(stderr, "rendered %dx%d at %d spp in %s: %ssamples/s, %srays/s (%.0f%% any-hit), peak memory %.1f MiB\n",
                 film.width(), film.height(), spp, formatDuration(st.seconds).c_str(),
                 formatCount(double(st.samples) / t).c_str(), formatCount(double(st.rays) / t).c_str(),
                 st.rays ? 100.0 * double(st.shadowRays) / double(st.rays) : 0.0, double(peakMemoryBytes()) / (1 << 20));
    if (st.invalidSamples)
        std::fprintf(stderr, "warning: %llu invalid (NaN/inf/negative) samples were dropped, the first at pixel (%d, %d)\n",
                     (unsigned long long)st.invalidSamples, st.firstInvalidX, st.firstInvalidY);
    for (const auto &o : outputs) std::fprintf(stderr, "wrote %s\n", o.c_str());
}

/// "out/k.png" + "_denoised" -> "out/k_denoised.png".
std::string suffixedPath(const std::string &output, const std::string &suffix) {
    std::filesystem::path p(output);
    std::string ext = p.extension().string();
    return p.replace_extension().string() + suffix + ext;
}

/// After the render: the feature pass, then OUTPUT_denoised.EXT for each output (denoise)
/// and the feature images beside each .exr or .pfm output (features).
void writeDenoisedAndFeatures(const Scene &scene, const Film &film, const RenderJob &job,
                              const std::vector<std::string> &outputs) {
    auto start = std::chrono::steady_clock::now();
    // the filter's planes, the feature images, and the mean and variance images
    checkMemory(uint64_t(film.pixelCount()) * ((job.denoise ? kDenoiseBytesPerPixel : 0) + 6 * sizeof(Color3)),
                "denoising a " + std::to_string(film.width()) + "x" + std::to_string(film.height()) + " image");
    GBuffer g = renderGBuffer(scene, film.x0(), film.y0(), film.width(), film.height(), kFeatureSpp, job.threads);
    Image color = film.image(), var = film.varianceOfMean();
    std::vector<std::string> wrote;
    if (job.features) {
        for (const auto &o : outputs) {
            std::string ext = fileExtension(o);
            if (ext != ".exr" && ext != ".pfm") continue;  // normals are signed: float formats only
            for (auto [img, suffix] : {std::pair{&g.albedo, "_albedo"}, {&g.normal, "_normal"}, {&var, "_variance"}}) {
                img->write(suffixedPath(o, suffix));
                wrote.push_back(suffixedPath(o, suffix));
            }
        }
        if (wrote.empty()) std::fprintf(stderr, "warning: --features needs an .exr or .pfm output; none written\n");
    }
    if (job.denoise) {
        DenoiseInput in{&color, &var, &g.albedo, &g.albedoVar, &g.normal, &g.normalVar};
        DenoiseOptions opts;
        opts.threads = job.threads;
        Image out = denoise(in, opts);
        for (const auto &o : outputs) {
            out.write(denoisedPath(o), job.exposure);
            wrote.push_back(denoisedPath(o));
        }
    }
    if (!job.quiet) {
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(stderr, "%s in %s (features at %d spp)\n", job.denoise ? "denoised" : "features written",
                     formatDuration(s).c_str(), kFeatureSpp);
        for (const auto &w : wrote) std::fprintf(stderr, "wrote %s\n", w.c_str());
    }
}

}  // namespace

std::string denoisedPath(const std::string &output) { return suffixedPath(output, "_denoised"); }

std::string contentHash(const std::string &bytes) {
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)h);
    return buf;
}

int runRenderJob(const RenderJob &job) {
    try {
        if (job.spp == 0 || job.spp < -1 || job.spp > (1 << 24))
            throw std::runtime_error("--spp: expected 1 to 16777216, got " + std::to_string(job.spp));
        if (job.threads < 0 || job.threads > 1024) throw std::runtime_error("--threads: expected 0 to 1024");
        if (!std::isfinite(job.exposure)) throw std::runtime_error("--exposure: expected a finite number");
        if (!(job.checkpointSeconds >= 0) || job.checkpointSeconds > 1e7)
            throw std::runtime_error("--checkpoint: expected a number of seconds >= 0");

        std::vector<std::string> outputs = job.outputs;
        if (outputs.empty()) {
            std::filesystem::path base =
                std::filesystem::path(job.resume.empty() ? job.scenePath : job.resume).replace_extension();
            outputs = {base.string() + ".exr", base.string() + ".png"};
        }
        for (const auto &o : outputs)
            if (!isWritableImageExtension(fileExtension(o)))
                throw std::runtime_error("-o " + o + ": unknown image format \"" + fileExtension(o) +
                                         "\" (expected .exr, .png, .jpg, .hdr or .pfm)");

        LoadOptions lo;
        lo.printWarnings = !job.quiet;
        lo.allowUnknownKeys = job.allowUnknownKeys;
        auto loadStart = std::chrono::steady_clock::now();
        // Read once: the checkpoint's hash is of the very text that was loaded.
        std::string sceneText = readSceneFile(job.scenePath);
        auto scene = loadSceneFromString(sceneText, job.scenePath, lo);
        double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loadStart).count();
        if (!job.quiet) {
            const PixelFilter &f = scene->camera.filter();
            bool pixelBox = f.type() == PixelFilter::Type::Box && f.radius() == 0.5f;  // the default
            std::fprintf(stderr, "loaded %s in %s (%zu shapes, %zu primitives, %zu lights%s%s)\n", job.scenePath.c_str(),
                         formatDuration(loadSeconds).c_str(), scene->shapes.size(), scene->accelerator().primitives(),
                         scene->lights.size(), scene->accelerator().compact() ? ", compact BVH" : "",
                         pixelBox ? "" : (", " + f.describe() + " pixel filter").c_str());
        }
        if (job.spp > 0) scene->sampler->setSamplesPerPixel(job.spp);
        if (!job.resolution.empty()) {
            std::vector<long> r;
            if (!parseInts(job.resolution, r, 2) || r[0] < 1 || r[1] < 1 || r[0] > kMaxResolution || r[1] > kMaxResolution)
                throw std::runtime_error("--resolution: expected WxH with 1 to 16384 per side, got \"" + job.resolution + "\"");
            scene->camera.setResolution(int(r[0]), int(r[1]));
        }
        RenderOptions ro;
        ro.threads = job.threads;
        ro.quiet = job.quiet;
        ro.cancel = job.cancel;
        if (!job.crop.empty()) {
            std::vector<long> c;
            const Camera &cam = scene->camera;
            if (!parseInts(job.crop, c, 4) || c[0] >= c[2] || c[1] >= c[3] || c[2] > cam.width() || c[3] > cam.height())
                throw std::runtime_error("--crop: expected X0,Y0,X1,Y1 inside the " + std::to_string(cam.width()) + "x" +
                                         std::to_string(cam.height()) + " image with X0<X1, Y0<Y1, got \"" + job.crop + "\"");
            ro.cropX0 = int(c[0]);
            ro.cropY0 = int(c[1]);
            ro.cropX1 = int(c[2]);
            ro.cropY1 = int(c[3]);
        }

        RenderRecord record;
        record.sceneHash = contentHash(sceneText);
        record.fullWidth = scene->camera.width();
        record.fullHeight = scene->camera.height();
        Film film;
        if (!job.resume.empty()) {
            RenderRecord was;
            film = Film::readCheckpoint(job.resume, was);
            auto mismatch = [&](const std::string &what) {
                throw std::runtime_error("--resume " + job.resume + ": " + what);
            };
            if (was.sceneHash != record.sceneHash) mismatch("it was rendered from a different scene file");
            if (was.fullWidth != record.fullWidth || was.fullHeight != record.fullHeight)
                mismatch("it is " + std::to_string(was.fullWidth) + "x" + std::to_string(was.fullHeight) +
                         ", the camera now " + std::to_string(record.fullWidth) + "x" + std::to_string(record.fullHeight));
            Film window = makeFilm(scene->camera, ro);
            if (window.x0() != film.x0() || window.y0() != film.y0() || window.width() != film.width() ||
                window.height() != film.height())
                mismatch("its pixel window differs from this render's (same --crop needed)");
            if (job.seed >= 0 && uint64_t(job.seed) != was.seed)
                mismatch("it was rendered with seed " + std::to_string(was.seed) + ", not " + std::to_string(job.seed));
            if (film.maxCount() > uint32_t(scene->sampler->samplesPerPixel()))
                mismatch("it already has " + std::to_string(film.maxCount()) + " spp, more than the " +
                         std::to_string(scene->sampler->samplesPerPixel()) + " asked for");
            scene->sampler->setSeed(was.seed);
            if (!job.quiet && !scene->sampler->samePatternAt(was.targetSpp))
                std::fprintf(stderr,
                             "warning: the %s pattern depends on spp (%d before, %d now): the samples added are not "
                             "stratified with the earlier ones (the sobol sampler extends cleanly)\n",
                             scene->sampler->name(), was.targetSpp, scene->sampler->samplesPerPixel());
            if (!job.quiet)
                std::fprintf(stderr, "resuming %s: %u to %u spp per pixel done\n", job.resume.c_str(), film.minCount(),
                             film.maxCount());
        } else {
            if (job.seed >= 0) scene->sampler->setSeed(uint64_t(job.seed));
            film = makeFilm(scene->camera, ro);
        }
        record.seed = scene->sampler->seed();
        record.targetSpp = scene->sampler->samplesPerPixel();
        if (job.checkpointSeconds > 0) {
            ro.checkpointSeconds = job.checkpointSeconds;
            ro.checkpoint = [&](const Film &f) { f.write(outputs, record, job.exposure); };
        }

        RenderStats st;
        render(*scene, ro, film, st);
        if (job.strict && st.invalidSamples) {
            std::fprintf(stderr, "error: %llu invalid (NaN/inf/negative) samples, the first at pixel (%d, %d); no image written\n",
                         (unsigned long long)st.invalidSamples, st.firstInvalidX, st.firstInvalidY);
            return kExitInvalidSamples;
        }
        film.write(outputs, record, job.exposure);
        if (!job.quiet) report(st, film, record.targetSpp, outputs);
        if ((job.denoise || job.features) && st.interrupted) {
            std::fprintf(stderr, "note: an interrupted render is not denoised (and has no feature images)\n");
        } else if (job.denoise || job.features) {
            if (film.hasVariance())
                writeDenoisedAndFeatures(*scene, film, job, outputs);
            else
                std::fprintf(stderr, "warning: not denoised: %s holds no per-pixel variance (it was a finished image)\n",
                             job.resume.c_str());
        }
        if (st.interrupted) {
            uint64_t want = uint64_t(record.targetSpp) * film.pixelCount();
            std::string next = "write an .exr output to be able to resume";
            for (const auto &o : outputs)
                if (fileExtension(o) == ".exr") {
                    next = "continue with --resume " + o;
                    break;
                }
            std::fprintf(stderr, "interrupted: saved %.1f%% of the samples (%u to %u spp per pixel); %s\n",
                         want ? 100.0 * double(film.totalSamples()) / double(want) : 100.0, film.minCount(),
                         film.maxCount(), next.c_str());
            return kExitInterrupted;
        }
        return kExitOk;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kExitError;
    }
}

}  // namespace musa
