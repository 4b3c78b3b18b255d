// One `musa render` run: load the scene, apply the command line's overrides, render
// (optionally resuming a checkpoint and writing checkpoints), write the outputs and
// report. Kept out of app/ so tests can run it in-process.
#pragma once
#include <atomic>
#include <string>
#include <vector>

namespace musa {

struct RenderJob {
    std::string scenePath;
    std::vector<std::string> outputs;  ///< empty: SCENE.exr and SCENE.png (or the resumed file)
    int spp = -1;                      ///< -1: the scene's sampler
    int threads = 0;
    bool onePath = false;              ///< one path at a time, not the batched renderer
    long long seed = -1;               ///< -1: the scene's (or the checkpoint's)
    std::string resolution;            ///< "WxH" or ""
    std::string crop;                  ///< "X0,Y0,X1,Y1" or ""
    std::string samples;               ///< "A:B": only sample indices A to B-1 (a part, job/merge.h), or ""
    float exposure = 0;
    bool quiet = false;
    bool strict = false;
    bool allowUnknownKeys = false;     ///< unknown scene keys are warnings, not errors
    std::vector<std::string> defines;  ///< "name=value": a Mitsuba XML scene's $parameters (-D)
    double checkpointSeconds = 0;      ///< 0: no periodic checkpoints
    std::string resume;                ///< EXR to continue from, or ""
    std::string denoise;               ///< "" or musa, oidn, auto (job/denoising.h): also OUTPUT_denoised.EXT
    bool features = false;             ///< also write OUTPUT_albedo/_normal/_variance beside .exr/.pfm outputs
    std::string statsPath;             ///< "" or a .json file for the render's statistics (scripts, benchmarks)
    std::string preview;               ///< "" or HOST:PORT of the browser preview (preview/preview_server.h)
    std::string previewBind;           ///< "" or HOST[:PORT]: serve the preview there, loopback or not
    bool previewHold = false;          ///< keep the preview up after the render, until Ctrl-C
    std::string tev;                   ///< "" or HOST:PORT of a tev or HDRView to stream to
    /// Ctrl-C's flag; the preview's stop button sets it too.
    std::atomic<bool> *cancel = nullptr;
};

/// Exit codes of a render.
enum RenderExit { kExitOk = 0, kExitError = 1, kExitInvalidSamples = 3, kExitInterrupted = 130 };

/// Runs the job, printing progress, the summary and one-line errors on stderr.
int runRenderJob(const RenderJob &job);

/// One `musa merge` run: parts of a render (job/merge.h) added into one film, written to
/// every output (an .exr of a merge that is still a part keeps its sums, to merge again).
struct MergeJob {
    std::vector<std::string> parts;
    std::vector<std::string> outputs;
    float exposure = 0;
    bool quiet = false;
};

/// Runs the merge: 0, or 1 with a one-line error naming the file at fault.
int runMergeJob(const MergeJob &job);

/// Where the denoised version of an output goes: "out/kitchen.png" -> "out/kitchen_denoised.png".
std::string denoisedPath(const std::string &output);

/// FNV-1a 64-bit hash of bytes, as 16 hex digits (identifies a scene file in checkpoints).
std::string contentHash(const std::string &bytes);

}  // namespace musa
