// The musa command line: `musa render SCENE.json [options]`.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <unistd.h>
#include "render/progress.h"
#include "render/ray_probe.h"
#include "job/render_job.h"
#include "loader/loader.h"
#include "core/rng.h"
#include "lights/environment_map.h"

namespace {

std::atomic<bool> gInterrupted{false};

void onSigint(int) {
    if (gInterrupted.exchange(true)) _exit(130);  // second Ctrl-C: leave at once
    const char msg[] = "\ninterrupted: saving what is rendered (Ctrl-C again to quit)\n";
    ssize_t r = write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)r;
}

}  // namespace

int main(int argc, char **argv) {
    CLI::App app{"musa: a physically based path tracer for darts-style JSON scenes"};
    app.set_version_flag("--version", std::string("musa ") + MUSA_VERSION);
    app.require_subcommand(1);

    auto *render = app.add_subcommand("render", "Render a scene");
    musa::RenderJob job;
    render->add_option("scene", job.scenePath, "Scene file (JSON)")->required();
    render->add_option("-o,--output", job.outputs,
                       "Output image(s); format by extension: .exr .png .jpg .hdr .pfm (default: SCENE.exr and SCENE.png)");
    render->add_option("--spp", job.spp, "Samples per pixel (overrides the scene's sampler)");
    render->add_option("--threads", job.threads, "Worker threads (default: all cores)");
    render->add_option("--seed", job.seed, "Random seed (default 53, as darts)");
    render->add_option("--resolution", job.resolution, "Image size WxH (overrides the camera's)");
    render->add_option("--crop", job.crop, "Render only pixels X0,Y0,X1,Y1 (X1, Y1 exclusive)");
    render->add_option("--exposure", job.exposure, "Exposure in stops applied to PNG/JPEG output");
    render->add_flag("-q,--quiet", job.quiet, "No progress or summary output");
    render->add_flag("--strict", job.strict, "Fail (exit 3, no image written) if any sample is NaN, infinite or negative");
    const char *allowKeysHelp = "Warn about unknown scene keys and ignore them, instead of failing (scenes written for other renderers)";
    render->add_flag("--allow-unknown-keys", job.allowUnknownKeys, allowKeysHelp);
    render->add_option("--checkpoint", job.checkpointSeconds, "Write the outputs every SECONDS while rendering");
    render->add_flag("--denoise", job.denoise,
                     "Also write each output denoised, as NAME_denoised.EXT (feature-guided non-local means)");
    render->add_flag("--features", job.features,
                     "Also write the denoiser's inputs beside each .exr/.pfm output: NAME_albedo, NAME_normal, NAME_variance");
    render->add_option("--resume", job.resume,
                       "Continue the render saved in this EXR (a checkpoint or an interrupted render) to the spp asked for");

    // Diagnostics of environment-map importance sampling (the spec's pictures).
    auto *envPdf = app.add_subcommand("envmap-pdf", "Write an environment map's sampling density as an image");
    std::string mapPath, diagOut;
    float diagExposure = 0;
    bool diagCompensated = false;
    const char *compensatedHelp =
        "The distribution the MIS path tracers sample (luminance above the map's mean), not the full one";
    envPdf->add_option("map", mapPath, "Lat-long map (.exr, .hdr, .pfm)")->required();
    envPdf->add_option("-o,--output", diagOut, "Output image")->required();
    envPdf->add_option("--exposure", diagExposure, "Exposure (stops) of a PNG or JPEG, on top of its median at mid-grey");
    envPdf->add_flag("--compensated", diagCompensated, compensatedHelp);
    auto *envSamples = app.add_subcommand("envmap-samples", "Mark drawn samples (red) over an environment map");
    int sampleCount = 1000;
    envSamples->add_option("map", mapPath, "Lat-long map (.exr, .hdr, .pfm)")->required();
    envSamples->add_option("-o,--output", diagOut, "Output image")->required();
    envSamples->add_option("--count", sampleCount, "Number of samples")->check(CLI::Range(1, 100000000));
    envSamples->add_option("--exposure", diagExposure, "Exposure (stops) of the map underneath");
    envSamples->add_flag("--compensated", diagCompensated, compensatedHelp);

    auto *rayBench = app.add_subcommand("raybench", "Measure the raw incoherent rays/s Embree reaches on a scene's geometry");
    std::string probeScene;
    long long probeRays = 8 << 20;
    int probeThreads = 0;
    rayBench->add_option("scene", probeScene, "Scene file (JSON)")->required();
    rayBench->add_option("--rays", probeRays, "Number of random rays")->check(CLI::Range(1LL, 1LL << 34));
    rayBench->add_option("--threads", probeThreads, "Worker threads (default: all cores)")->check(CLI::Range(0, 1024));
    bool probeAllowKeys = false;
    rayBench->add_flag("--allow-unknown-keys", probeAllowKeys, allowKeysHelp);

    CLI11_PARSE(app, argc, argv);

    if (rayBench->parsed()) {
        try {
            musa::LoadOptions lo;
            lo.printWarnings = false;
            lo.allowUnknownKeys = probeAllowKeys;
            auto scene = musa::loadScene(probeScene, lo);
            struct Mode {
                const char *name;
                musa::RayQuery query;
                bool packets;
            };
            const Mode modes[] = {{"closest hit, one ray at a time", musa::RayQuery::Closest, false},
                                  {"any hit (shadow rays), one at a time", musa::RayQuery::Any, false},
                                  {"closest hit, packets of 8", musa::RayQuery::Closest, true},
                                  {"any hit, packets of 8", musa::RayQuery::Any, true}};
            for (const Mode &m : modes) {
                musa::RayProbeResult r = musa::probeRayThroughput(*scene, uint64_t(probeRays), probeThreads, m.query, m.packets);
                if (r.rays == 0) throw std::runtime_error(probeScene + ": the scene has no bounded geometry to probe");
                if (&m == modes)
                    std::printf("raw Embree throughput, %llu random rays, %.0f%% hit:\n", (unsigned long long)r.rays,
                                100 * r.hitFraction);
                std::printf("  %-38s %s rays/s (%.2f s)\n", m.name, musa::formatCount(r.raysPerSecond()).c_str(),
                            r.seconds);
            }
            return 0;
        } catch (const std::exception &e) {
            std::fprintf(stderr, "error: %s\n", e.what());
            return 1;
        }
    }

    if (envPdf->parsed() || envSamples->parsed()) {
        try {
            auto img = std::make_shared<musa::Image>(musa::Image::read(mapPath));
            musa::EnvironmentMap env(img, 1, musa::Transform());
            if (envPdf->parsed()) {
                musa::Image pdf = env.pdfImage(diagCompensated);
                // A PNG or JPEG shows the density like a photograph of the map: the median
                // lit texel at 0.18 (mid-grey), so the sky and ground read and a sun
                // clips to white. Float formats keep absolute values (per steradian).
                if (musa::isEightBitImageExtension(musa::fileExtension(diagOut))) {
                    std::vector<float> lit;
                    for (const auto &c : pdf.pixels())
                        if (c.r > 0) lit.push_back(c.r);
                    if (!lit.empty()) {
                        std::nth_element(lit.begin(), lit.begin() + long(lit.size() / 2), lit.end());
                        float k = 0.18f / lit[lit.size() / 2];
                        for (auto &c : pdf.pixels()) c = c * k;
                    }
                }
                pdf.write(diagOut, diagExposure);  // the exposure applies to 8-bit images only
            } else {
                musa::Image out = *img;
                float mult = std::exp2(diagExposure);
                for (auto &c : out.pixels()) c = c * mult;
                musa::PCG32 rng(53, 1);
                for (int i = 0; i < sampleCount; ++i) {
                    musa::LightSample ls;
                    if (!env.sample(musa::LightContext(musa::Vec3f(0), musa::Vec3f(0), diagCompensated), rng.next2D(), 0, ls))
                        continue;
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

    std::signal(SIGINT, onSigint);
    std::signal(SIGTERM, onSigint);
    job.cancel = &gInterrupted;
    return musa::runRenderJob(job);
}
