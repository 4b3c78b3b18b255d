// The musa command line: `musa render SCENE.json [options]`, `musa merge PARTS -o OUT`.
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <unistd.h>
#include "job/render_job.h"
#include "tools/envmap_diagnostics.h"
#include "tools/raybench.h"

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
    render->add_option("--samples", job.samples,
                       "Render only sample indices A to B-1 of each pixel (A:B), as the whole render would take them: a "
                       "part for musa merge");
    render->add_option("--exposure", job.exposure, "Exposure in stops applied to PNG/JPEG output");
    render->add_flag("-q,--quiet", job.quiet, "No progress or summary output");
    render->add_flag("--one-path", job.onePath,
                     "Trace one path at a time (as before the batched renderer; the same image up to rounding)");
    render->add_flag("--strict", job.strict, "Fail (exit 3, no image written) if any sample is NaN, infinite or negative");
    const char *allowKeysHelp = "Warn about unknown scene keys and ignore them, instead of failing (scenes written for other renderers)";
    render->add_flag("--allow-unknown-keys", job.allowUnknownKeys, allowKeysHelp);
    render->add_option("-D,--define", job.defines,
                       "NAME=VALUE: set a Mitsuba XML scene's $NAME (over its <default>); repeat for several");
    render->add_option("--checkpoint", job.checkpointSeconds, "Write the outputs every SECONDS while rendering");
    render->add_option("--denoise", job.denoise,
                       "Also write each output denoised, as NAME_denoised.EXT: musa (the default: feature-guided non-local "
                       "means), oidn (Intel Open Image Denoise, from pyoidn) or auto (oidn if it loads, else musa)")
        ->expected(0, 1)
        ->default_str("musa")
        ->check(CLI::IsMember({"musa", "oidn", "auto"}));
    render->add_flag("--features", job.features,
                     "Also write the denoiser's inputs beside each .exr/.pfm output: NAME_albedo, NAME_normal, NAME_variance");
    render->add_option("--stats", job.statsPath, "Also write the render's statistics (seconds, samples, rays, ...) to this JSON file");
    render->add_option("--preview", job.preview,
                       "Watch the render in a browser: serve a page on HOST:PORT (default 127.0.0.1 and a free port) "
                       "and print its address, with its access token")
        ->expected(0, 1)
        ->default_str("127.0.0.1:0");
    render->add_option("--preview-bind", job.previewBind,
                       "Serve the preview on this address even if it is not loopback (HOST[:PORT]; other machines "
                       "can reach it)");
    render->add_flag("--preview-hold", job.previewHold, "Keep the preview up after the render ends, until Ctrl-C");
    render->add_option("--tev", job.tev, "Stream the image to a running tev or HDRView (HOST:PORT, default 127.0.0.1:14158)")
        ->expected(0, 1)
        ->default_str("127.0.0.1:14158");
    render->add_option("--resume", job.resume,
                       "Continue the render saved in this EXR (a checkpoint or an interrupted render) to the spp asked for");

    auto *merge = app.add_subcommand("merge", "Add parts of a render (musa render --samples A:B) into one image");
    musa::MergeJob mergeJob;
    merge->add_option("parts", mergeJob.parts, "EXRs of the parts (any order)")->required();
    merge->add_option("-o,--output", mergeJob.outputs, "Output image(s); format by extension")->required();
    merge->add_option("--exposure", mergeJob.exposure, "Exposure in stops applied to PNG/JPEG output");
    merge->add_flag("-q,--quiet", mergeJob.quiet, "No summary output");

    // Diagnostics of environment-map importance sampling (the spec's pictures).
    auto *envPdf = app.add_subcommand("envmap-pdf", "Write an environment map's sampling density as an image");
    musa::EnvmapDiagnosticOptions diag;
    const char *compensatedHelp =
        "The distribution the MIS path tracers sample (luminance above the map's mean), not the full one";
    envPdf->add_option("map", diag.mapPath, "Lat-long map (.exr, .hdr, .pfm)")->required();
    envPdf->add_option("-o,--output", diag.output, "Output image")->required();
    envPdf->add_option("--exposure", diag.exposure, "Exposure (stops) of a PNG or JPEG, on top of its median at mid-grey");
    envPdf->add_flag("--compensated", diag.compensated, compensatedHelp);
    auto *envSamples = app.add_subcommand("envmap-samples", "Mark drawn samples (red) over an environment map");
    envSamples->add_option("map", diag.mapPath, "Lat-long map (.exr, .hdr, .pfm)")->required();
    envSamples->add_option("-o,--output", diag.output, "Output image")->required();
    envSamples->add_option("--count", diag.count, "Number of samples")->check(CLI::Range(1, 100000000));
    envSamples->add_option("--exposure", diag.exposure, "Exposure (stops) of the map underneath");
    envSamples->add_flag("--compensated", diag.compensated, compensatedHelp);

    auto *rayBench = app.add_subcommand("raybench", "Measure the raw incoherent rays/s Embree reaches on a scene's geometry");
    musa::RayBenchOptions probe;
    rayBench->add_option("scene", probe.scenePath, "Scene file (JSON)")->required();
    rayBench->add_option("--rays", probe.rays, "Number of random rays")->check(CLI::Range(uint64_t(1), uint64_t(1) << 34));
    rayBench->add_option("--threads", probe.threads, "Worker threads (default: all cores)")->check(CLI::Range(0, 1024));
    rayBench->add_flag("--allow-unknown-keys", probe.allowUnknownKeys, allowKeysHelp);

    CLI11_PARSE(app, argc, argv);

    if (rayBench->parsed()) return musa::runRayBench(probe);
    if (merge->parsed()) return musa::runMergeJob(mergeJob);
    if (envPdf->parsed() || envSamples->parsed()) {
        try {
            if (envPdf->parsed()) musa::writeEnvmapPdf(diag);
            else musa::writeEnvmapSamples(diag);
            std::fprintf(stderr, "wrote %s\n", diag.output.c_str());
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
