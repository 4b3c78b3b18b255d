#include "job/render_job.h"
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include "core/resources.h"
#include <nlohmann/json.hpp>
#include "job/denoising.h"
#include "render/gbuffer.h"
#include "render/progress.h"
#include "cameras/camera.h"
#include "filters/pixel_filter.h"
#include "job/job.h"
#include "render/renderer.h"
#include "preview/preview_server.h"
#include "preview/tev_stream.h"
#include "samplers/sampler.h"
#include <thread>

namespace musa {

namespace {

/// n non-negative integers of at most six digits parted by one of `separators` ("WxH" or
/// "W,H"; "X0,Y0,X1,Y1"; "A:B"), with spaces allowed around each.
bool parseInts(const std::string &s, std::vector<long> &out, size_t n, const std::string &separators) {
    out.clear();
    size_t k = 0;
    auto skipSpaces = [&] {
        while (k < s.size() && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
    };
    for (size_t i = 0; i < n; ++i) {
        skipSpaces();
        if (i > 0) {
            char c = k < s.size() ? s[k] : '\0';
            if (c == '\0' || separators.find(c) == std::string::npos) return false;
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

/// "64 spp", or "samples 64:128 of 256 spp" for a part of a render.
std::string describeSamples(const RenderRecord &r) {
    std::string spp = std::to_string(r.targetSpp) + " spp";
    return r.partial() ? "samples " + std::to_string(r.sampleBegin) + ":" + std::to_string(r.end()) + " of " + spp : spp;
}

void report(const RenderStats &st, const Film &film, const RenderRecord &rec, const std::vector<std::string> &outputs) {
    double t = std::max(st.seconds, 1e-9);
    std::fprintf(stderr, "rendered %dx%d at %s in %s: %ssamples/s, %srays/s (%.0f%% any-hit), peak memory %.1f MiB\n",
                 film.width(), film.height(), describeSamples(rec).c_str(), formatDuration(st.seconds).c_str(),
                 formatCount(double(st.samples) / t).c_str(), formatCount(double(st.rays) / t).c_str(),
                 st.rays ? 100.0 * double(st.shadowRays) / double(st.rays) : 0.0, double(peakMemoryBytes()) / (1 << 20));
    if (st.invalidSamples)
        std::fprintf(stderr, "warning: %llu invalid (NaN/inf/negative) samples were dropped, the first at pixel (%d, %d)\n",
                     (unsigned long long)st.invalidSamples, st.firstInvalidX, st.firstInvalidY);
    for (const auto &o : outputs) std::fprintf(stderr, "wrote %s\n", o.c_str());
}

/// The render's statistics as JSON (written atomically), for scripts: exact seconds,
/// samples, rays, passes and the film's sample counts.
void writeStats(const std::string &path, const RenderStats &st, const Film &film, const RenderSettings &s) {
    nlohmann::json j = {{"seconds", st.seconds},
                        {"samples", st.samples},
                        {"rays", st.rays},
                        {"shadow_rays", st.shadowRays},
                        {"passes", st.passes},
                        {"batched", st.batched},
                        {"invalid_samples", st.invalidSamples},
                        {"interrupted", st.interrupted},
                        {"spp", s.spp},
                        {"seed", s.seed},
                        {"spp_done", film.minCount()},
                        {"width", film.width()},
                        {"height", film.height()},
                        {"peak_memory_bytes", peakMemoryBytes()}};
    writeAtomically(path, [&](const std::string &tmp) {
        std::ofstream f(tmp, std::ios::binary);
        f << j.dump(2) << "\n";
        if (!f) throw std::runtime_error("--stats " + path + ": cannot write");
    });
}

/// "out/k.png" + "_denoised" -> "out/k_denoised.png".
std::string suffixedPath(const std::string &output, const std::string &suffix) {
    std::filesystem::path p(output);
    std::string ext = p.extension().string();
    return p.replace_extension().string() + suffix + ext;
}

/// After the render: the feature pass, then OUTPUT_denoised.EXT for each output (denoise)
/// and the feature images beside each .exr or .pfm output (features).
void writeDenoisedAndFeatures(const Scene &scene, const RenderSettings &settings, const Film &film, const RenderJob &job,
                              const std::vector<std::string> &outputs) {
    auto start = std::chrono::steady_clock::now();
    Denoised d;
    if (job.denoise.empty()) {  // features only
        d.features = renderGBuffer(scene, settings, film.x0(), film.y0(), film.width(), film.height(), kFeatureSpp);
        d.variance = film.varianceOfMean();
    } else {
        d = denoiseFilm(scene, settings, film, parseDenoiser(job.denoise));
    }
    std::vector<std::string> wrote;
    if (job.features) {
        for (const auto &o : outputs) {
            std::string ext = fileExtension(o);
            if (ext != ".exr" && ext != ".pfm") continue;  // normals are signed: float formats only
            for (auto [img, suffix] : {std::pair{&d.features.albedo, "_albedo"}, {&d.features.normal, "_normal"},
                                       {&d.variance, "_variance"}}) {
                img->write(suffixedPath(o, suffix));
                wrote.push_back(suffixedPath(o, suffix));
            }
        }
        if (wrote.empty()) std::fprintf(stderr, "warning: --features needs an .exr or .pfm output; none written\n");
    }
    if (!job.denoise.empty()) {
        for (const auto &o : outputs) {
            d.image.write(denoisedPath(o), job.exposure);
            wrote.push_back(denoisedPath(o));
        }
    }
    if (!job.quiet) {
        double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (job.denoise.empty())
            std::fprintf(stderr, "features written in %s (%d spp)\n", formatDuration(s).c_str(), kFeatureSpp);
        else
            std::fprintf(stderr, "denoised by %s in %s (features at %d spp)\n",
                         d.method == "oidn" ? "Intel Open Image Denoise" : "musa's filter", formatDuration(s).c_str(),
                         kFeatureSpp);
        for (const auto &w : wrote) std::fprintf(stderr, "wrote %s\n", w.c_str());
    }
}

}  // namespace

int runMergeJob(const MergeJob &job) {
    try {
        if (job.outputs.empty()) throw std::runtime_error("merge: no output (-o OUT.exr)");
        if (!std::isfinite(job.exposure)) throw std::runtime_error("--exposure: expected a finite number");
        for (const auto &out : job.outputs)
            if (!isWritableImageExtension(fileExtension(out)))
                throw std::runtime_error("-o " + out + ": unknown image format \"" + fileExtension(out) +
                                         "\" (expected .exr, .png, .jpg, .hdr or .pfm)");
        std::vector<RenderPart> parts;
        for (const auto &path : job.parts) parts.push_back(readRenderPart(path));
        RenderPart merged = mergeParts(std::move(parts));
        merged.film.write(job.outputs, merged.record, job.exposure);
        if (!job.quiet) {
            std::fprintf(stderr, "merged %zu part%s: %dx%d at %s%s\n", job.parts.size(), job.parts.size() == 1 ? "" : "s",
                         merged.film.width(), merged.film.height(), describeSamples(merged.record).c_str(),
                         merged.record.partial() ? " (a part still: merge it with the rest)" : "");
            for (const auto &o : job.outputs) std::fprintf(stderr, "wrote %s\n", o.c_str());
        }
        return kExitOk;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kExitError;
    }
}

std::string denoisedPath(const std::string &output) { return suffixedPath(output, "_denoised"); }

int runRenderJob(const RenderJob &job) {
    try {
        RenderOverrides o;
        o.spp = job.spp;
        o.seed = job.seed;
        RenderControls ctl;
        ctl.threads = job.threads;
        ctl.quiet = job.quiet;
        ctl.batched = !job.onePath;
        ctl.cancel = job.cancel;
        ctl.checkpointSeconds = job.checkpointSeconds;
        checkSettings(o, ctl);
        if (!job.denoise.empty()) checkDenoiser(parseDenoiser(job.denoise));
        if (!std::isfinite(job.exposure)) throw std::runtime_error("--exposure: expected a finite number");
        std::vector<std::string> outputs = job.outputs;
        if (outputs.empty()) {
            std::filesystem::path base =
                std::filesystem::path(job.resume.empty() ? job.scenePath : job.resume).replace_extension();
            outputs = {base.string() + ".exr", base.string() + ".png"};
        }
        for (const auto &out : outputs)
            if (!isWritableImageExtension(fileExtension(out)))
                throw std::runtime_error("-o " + out + ": unknown image format \"" + fileExtension(out) +
                                         "\" (expected .exr, .png, .jpg, .hdr or .pfm)");

        LoadOptions lo;
        lo.printWarnings = !job.quiet;
        lo.allowUnknownKeys = job.allowUnknownKeys;
        for (const std::string &d : job.defines) {
            const size_t eq = d.find('=');
            if (eq == std::string::npos || eq == 0)
                throw std::runtime_error("-D " + d + ": expected NAME=VALUE (a Mitsuba XML scene's parameter)");
            lo.parameters[d.substr(0, eq)] = d.substr(eq + 1);
        }
        auto loadStart = std::chrono::steady_clock::now();
        Job render = Job::fromFile(job.scenePath, lo);
        const Scene &scene = render.scene();
        double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loadStart).count();
        if (!job.quiet) {
            const PixelFilter &f = scene.camera.filter();
            bool pixelBox = f.type() == PixelFilter::Type::Box && f.radius() == 0.5f;  // the default
            std::fprintf(stderr, "loaded %s in %s (%zu shapes, %zu primitives, %zu lights%s%s)\n", job.scenePath.c_str(),
                         formatDuration(loadSeconds).c_str(), scene.shapes.size(), scene.accelerator().primitives(),
                         scene.lights.size(), scene.accelerator().compact() ? ", compact BVH" : "",
                         pixelBox ? "" : (", " + f.describe() + " pixel filter").c_str());
        }
        if (!job.resolution.empty()) {
            std::vector<long> r;
            if (!parseInts(job.resolution, r, 2, ",xX"))
                throw std::runtime_error("--resolution: expected WxH with 1 to 16384 per side, got \"" + job.resolution + "\"");
            o.width = int(r[0]);
            o.height = int(r[1]);
        }
        if (!job.crop.empty()) {
            std::vector<long> c;
            if (!parseInts(job.crop, c, 4, ","))
                throw std::runtime_error("--crop: expected X0,Y0,X1,Y1 (whole numbers), got \"" + job.crop + "\"");
            o.crop = true;
            o.cropX0 = int(c[0]);
            o.cropY0 = int(c[1]);
            o.cropX1 = int(c[2]);
            o.cropY1 = int(c[3]);
        }
        if (!job.samples.empty()) {
            std::vector<long> r;
            if (!parseInts(job.samples, r, 2, ":"))
                throw std::runtime_error("--samples: expected A:B (sample indices A to B-1), got \"" + job.samples + "\"");
            o.sampleBegin = int(r[0]);
            o.sampleEnd = int(r[1]);
            if (o.sampleEnd == 0)
                throw std::runtime_error("--samples: expected A:B with A < B, got \"" + job.samples + "\"");
        }
        render.setOverrides(o);  // (its values are checked against the scene by render.settings())
        if (job.checkpointSeconds > 0) ctl.checkpoint = [&](const Film &) { render.write(outputs, job.exposure); };
        render.setControls(ctl);
        if (!job.resume.empty()) {
            render.resume(job.resume);
            const RenderRecord &was = *render.resumedRecord();
            int spp = render.settings().spp;
            if (!job.quiet && !renderSampler(scene, render.settings())->samePatternAt(was.targetSpp))
                std::fprintf(stderr,
                             "warning: the %s pattern depends on spp (%d before, %d now): the samples added are not "
                             "stratified with the earlier ones (the sobol sampler extends cleanly)\n",
                             scene.sampler->name(), was.targetSpp, spp);
            if (!job.quiet)
                std::fprintf(stderr, "resuming %s: %u to %u spp per pixel done\n", job.resume.c_str(),
                             render.film().minCount(), render.film().maxCount());
        }
        RenderSettings settings = render.settings();

        // Watchers: the browser preview and the tev stream read a copy of the film after
        // each pass, on threads of their own.
        std::unique_ptr<LiveRender> live;
        std::unique_ptr<PreviewServer> server;
        std::unique_ptr<TevStream> tev;
        if (!job.preview.empty() || !job.previewBind.empty() || !job.tev.empty())
            live = std::make_unique<LiveRender>(scene, settings, std::filesystem::path(job.scenePath).filename().string());
        if (!job.preview.empty() || !job.previewBind.empty()) {
            PreviewOptions po = job.previewBind.empty() ? parsePreviewAddress(job.preview, "--preview")
                                                        : parsePreviewAddress(job.previewBind, "--preview-bind");
            po.allowRemote = !job.previewBind.empty();
            server = std::make_unique<PreviewServer>(*live, po, job.cancel);
            std::fprintf(stderr, "preview: %s\n", server->url().c_str());
            if (!isLoopback(po.host))
                std::fprintf(stderr, "warning: the preview listens on %s, reachable from other machines by anyone with "
                                     "its address\n", po.host.c_str());
        }
        if (!job.tev.empty()) {
            PreviewOptions to = parsePreviewAddress(job.tev, "--tev");
            tev = std::make_unique<TevStream>(*live, to.host, to.port ? to.port : TevStream::kDefaultPort,
                                              std::filesystem::path(job.scenePath).filename().string());
        }
        // With --preview-hold, the page stays up on the finished render until Ctrl-C.
        auto hold = [&] {
            if (!server || !job.previewHold || !job.cancel) return;
            job.cancel->store(false);
            std::fprintf(stderr, "preview held at %s: Ctrl-C to quit\n", server->url().c_str());
            while (!job.cancel->load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        };

        RenderStats st = live ? render.render([&](const Film &f, const PassReport &r) {
            live->update(f, r);
            return true;
        })
                              : render.render();
        if (live) live->finish(render.film(), st.interrupted);
        const Film &film = render.film();
        if (job.strict && st.invalidSamples) {
            std::fprintf(stderr, "error: %llu invalid (NaN/inf/negative) samples, the first at pixel (%d, %d); no image written\n",
                         (unsigned long long)st.invalidSamples, st.firstInvalidX, st.firstInvalidY);
            return kExitInvalidSamples;
        }
        render.write(outputs, job.exposure);
        if (!job.quiet) report(st, film, render.record(), outputs);
        if (!job.statsPath.empty()) writeStats(job.statsPath, st, film, settings);
        if ((!job.denoise.empty() || job.features) && st.interrupted) {
            std::fprintf(stderr, "note: an interrupted render is not denoised (and has no feature images)\n");
        } else if (!job.denoise.empty() || job.features) {
            if (film.hasVariance()) {
                try {
                    writeDenoisedAndFeatures(scene, render.settings(), film, job, outputs);
                } catch (const std::runtime_error &e) {
                    if (!(job.cancel && job.cancel->load())) throw;
                    std::fprintf(stderr, "interrupted while denoising: the raw image is written, no denoised copy\n");
                    return kExitInterrupted;
                }
            }
            else
                std::fprintf(stderr, "warning: not denoised: %s holds no per-pixel variance (it was a finished image)\n",
                             job.resume.c_str());
        }
        if (st.interrupted) {
            uint64_t want = uint64_t(render.record().rangeSpp()) * film.pixelCount();
            std::string next = "write an .exr output to be able to resume";
            for (const auto &out : outputs)
                if (fileExtension(out) == ".exr") {
                    next = "continue with --resume " + out;
                    break;
                }
            std::fprintf(stderr, "interrupted: saved %.1f%% of the samples (%u to %u spp per pixel); %s\n",
                         want ? 100.0 * double(film.totalSamples()) / double(want) : 100.0, film.minCount(),
                         film.maxCount(), next.c_str());
            hold();
            return kExitInterrupted;
        }
        hold();
        return kExitOk;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return kExitError;
    }
}

}  // namespace musa
