// The musa command line: `musa render SCENE.json [options]`.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <regex>
#include <unistd.h>
#include "render/progress.h"
#include "render/renderer.h"
#include "core/rng.h"
#include "lights/environment_map.h"
#include "scene/loader.h"

namespace {

std::atomic<bool> gInterrupted{false};

void onSigint(int) {
    if (gInterrupted.exchange(true)) _exit(130);  // second Ctrl-C: leave at once
    const char msg[] = "\ninterrupted: saving what is rendered (Ctrl-C again to quit)\n";
    ssize_t r = write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)r;
}

/// "WxH" (n = 2) or "X0,Y0,X1,Y1" (n = 4) as non-negative integers.
bool parseInts(const std::string &s, std::vector<long> &out, size_t n) {
    std::regex re(n == 2 ? "^\\s*(\\d+)\\s*[xX,]\\s*(\\d+)\\s*$" : "^\\s*(\\d+)\\s*,\\s*(\\d+)\\s*,\\s*(\\d+)\\s*,\\s*(\\d+)\\s*$");
    std::smatch m;
    if (!std::regex_match(s, m, re)) return false;
    out.clear();
    for (size_t i = 1; i <= n; ++i) {
        if (m[i].length() > 6) return false;
        out.push_back(std::stol(m[i]));
    }
    return true;
}

}  // namespace

int main(int argc, char **argv) {
    CLI::App app{"musa: a physically based path tracer for darts-style JSON scenes"};
    app.set_version_flag("--version", std::string("musa ") + MUSA_VERSION);
    app.require_subcommand(1);

    auto *render = app.add_subcommand("render", "Render a scene");
    std::string scenePath;
    std::vector<std::string> outputs;
    int spp = -1, threads = 0;
    long long seed = -1;
    std::string resolution, crop;
    bool quiet = false;
    float exposure = 0;
    render->add_option("scene", scenePath, "Scene file (JSON)")->required();
    render->add_option("-o,--output", outputs,
                       "Output image(s); format by extension: .exr .png .hdr .pfm (default: SCENE.exr and SCENE.png)");
    render->add_option("--spp", spp, "Samples per pixel (overrides the scene's sampler)");
    render->add_option("--threads", threads, "Worker threads (default: all cores)");
    render->add_option("--seed", seed, "Random seed (default 53, as darts)");
    render->add_option("--resolution", resolution, "Image size WxH (overrides the camera's)");
    render->add_option("--crop", crop, "Render only pixels X0,Y0,X1,Y1 (X1, Y1 exclusive)");
    render->add_option("--exposure", exposure, "Exposure in stops applied to PNG output");
    render->add_flag("-q,--quiet", quiet, "No progress or summary output");
    bool strict = false;
    render->add_flag("--strict", strict, "Fail (exit 3, no image written) if any sample is NaN, infinite or negative");

    // Diagnostics of environment-map importance sampling (the spec's pictures).
    auto *envPdf = app.add_subcommand("envmap-pdf", "Write an environment map's sampling density as an image");
    std::string mapPath, diagOut;
    float diagExposure = 0;
    envPdf->add_option("map", mapPath, "Lat-long map (.exr, .hdr, .pfm)")->required();
    envPdf->add_option("-o,--output", diagOut, "Output image")->required();
    auto *envSamples = app.add_subcommand("envmap-samples", "Mark drawn samples (red) over an environment map");
    int sampleCount = 1000;
    envSamples->add_option("map", mapPath, "Lat-long map (.exr, .hdr, .pfm)")->required();
    envSamples->add_option("-o,--output", diagOut, "Output image")->required();
    envSamples->add_option("--count", sampleCount, "Number of samples")->check(CLI::Range(1, 100000000));
    envSamples->add_option("--exposure", diagExposure, "Exposure (stops) of the map underneath");

    CLI11_PARSE(app, argc, argv);

    if (envPdf->parsed() || envSamples->parsed()) {
        try {
            auto img = std::make_shared<musa::Image>(musa::Image::read(mapPath));
            musa::EnvironmentMap env(img, 1, musa::Transform());
            if (envPdf->parsed()) {
                musa::Image pdf = env.pdfImage();
                float mx = 0;
                for (auto &c : pdf.pixels()) mx = std::max(mx, c.r);
                // Normalised so the densest texel is 1 (PNG) - EXR keeps absolute values.
                if (musa::fileExtension(diagOut) == ".png" && mx > 0)
                    for (auto &c : pdf.pixels()) c = c / mx;
                pdf.write(diagOut);
            } else {
                musa::Image out = *img;
                float mult = std::exp2(diagExposure);
                for (auto &c : out.pixels()) c = c * mult;
                musa::PCG32 rng(53, 1);
                for (int i = 0; i < sampleCount; ++i) {
                    musa::LightSample ls;
                    if (!env.sample(musa::Vec3f(0), rng.next2D(), 0, ls)) continue;
                    musa::Vec2f uv = musa::EnvironmentMap::directionToUV(ls.wi);
                    int x = std::min(out.width() - 1, int(uv.x * out.width()));
                    int y = std::min(out.height() - 1, int(uv.y * out.height()));
                    out.at(x, y) = musa::Color3(1, 0, 0);
                }
                out.write(diagOut);
            }
            std::fprintf(stderr, "wrote %s\n", diagOut.c_str());
            return 0;
        } catch (const std::exception &e) {
            std::fprintf(stderr, "error: %s\n", e.what());
            return 1;
        }
    }

    try {
        if (spp == 0 || spp < -1 || spp > (1 << 24)) throw std::runtime_error("--spp: expected 1 to 16777216, got " + std::to_string(spp));
        if (threads < 0 || threads > 1024) throw std::runtime_error("--threads: expected 0 to 1024");
        if (!std::isfinite(exposure)) throw std::runtime_error("--exposure: expected a finite number");

        musa::LoadOptions lo;
        lo.printWarnings = !quiet;
        auto loadStart = std::chrono::steady_clock::now();
        auto scene = musa::loadScene(scenePath, lo);
        double loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loadStart).count();
        if (!quiet)
            std::fprintf(stderr, "loaded %s in %s (%zu shapes, %zu lights)\n", scenePath.c_str(),
                         musa::formatDuration(loadSeconds).c_str(), scene->shapes.size(), scene->lights.size());
        if (spp > 0) scene->sampler->setSamplesPerPixel(spp);
        if (seed >= 0) scene->sampler->setSeed(uint64_t(seed));
        if (!resolution.empty()) {
            std::vector<long> r;
            if (!parseInts(resolution, r, 2) || r[0] < 1 || r[1] < 1 || r[0] > musa::kMaxResolution ||
                r[1] > musa::kMaxResolution)
                throw std::runtime_error("--resolution: expected WxH with 1 to 16384 per side, got \"" + resolution + "\"");
            scene->camera.setResolution(int(r[0]), int(r[1]));
        }
        musa::RenderOptions ro;
        ro.threads = threads;
        ro.quiet = quiet;
        ro.cancel = &gInterrupted;
        if (!crop.empty()) {
            std::vector<long> c;
            if (!parseInts(crop, c, 4) || c[0] >= c[2] || c[1] >= c[3] || c[2] > scene->camera.width() ||
                c[3] > scene->camera.height())
                throw std::runtime_error("--crop: expected X0,Y0,X1,Y1 inside the " + std::to_string(scene->camera.width()) +
                                         "x" + std::to_string(scene->camera.height()) + " image with X0<X1, Y0<Y1, got \"" +
                                         crop + "\"");
            ro.cropX0 = int(c[0]);
            ro.cropY0 = int(c[1]);
            ro.cropX1 = int(c[2]);
            ro.cropY1 = int(c[3]);
        }
        if (outputs.empty()) {
            std::filesystem::path base = std::filesystem::path(scenePath).replace_extension();
            outputs = {base.string() + ".exr", base.string() + ".png"};
        }
        for (const auto &o : outputs) {
            std::string ext = musa::fileExtension(o);
            if (ext != ".exr" && ext != ".png" && ext != ".hdr" && ext != ".pfm")
                throw std::runtime_error("-o " + o + ": unknown image format \"" + ext + "\" (expected .exr, .png, .hdr or .pfm)");
        }

        std::signal(SIGINT, onSigint);
        std::signal(SIGTERM, onSigint);
        musa::RenderStats st;
        musa::Image img = musa::render(*scene, ro, st);
        if (strict && st.invalidSamples) {
            std::fprintf(stderr, "error: %llu invalid (NaN/inf/negative) samples, the first at pixel (%d, %d); no image written\n",
                         (unsigned long long)st.invalidSamples, st.firstInvalidX, st.firstInvalidY);
            return 3;
        }
        for (const auto &o : outputs) img.write(o, exposure);
        if (!quiet) {
            double t = std::max(st.seconds, 1e-9);
            std::fprintf(stderr, "rendered %dx%d at %d spp in %s: %ssamples/s, %srays/s, peak memory %.1f MiB\n",
                         img.width(), img.height(), scene->sampler->samplesPerPixel(),
                         musa::formatDuration(st.seconds).c_str(), musa::formatCount(double(st.samples) / t).c_str(),
                         musa::formatCount(double(st.rays) / t).c_str(), double(musa::peakMemoryBytes()) / (1 << 20));
            if (st.invalidSamples)
                std::fprintf(stderr, "warning: %llu invalid (NaN/inf/negative) samples were dropped, the first at pixel (%d, %d)\n",
                             (unsigned long long)st.invalidSamples, st.firstInvalidX, st.firstInvalidY);
            for (const auto &o : outputs) std::fprintf(stderr, "wrote %s\n", o.c_str());
        }
        if (st.interrupted) {
            std::fprintf(stderr, "interrupted: saved %zu of %zu tiles\n", st.tilesDone, st.tilesTotal);
            return 130;
        }
        return 0;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
