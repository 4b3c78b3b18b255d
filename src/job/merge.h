// Parts of a render and their exact merge. A part is the film of sample indices [A, B)
// of every pixel of a render (`musa render --samples A:B`, RenderOverrides::sampleBegin):
// each sample the very one the whole render would take at that index, kept in an EXR with
// each pixel's sums and counts. mergeParts adds parts of one render in sample order:
//
//   - bit for bit the film of the whole render where every part but the first is one pass
//     of the renderer's pass plan (render/renderer.h: [0,1) [1,2) [2,4) [4,8) [8,16), then
//     each [16k, 16k + 16)), since the renderer itself adds each pass's sums so;
//   - otherwise the same up to float rounding of the sums (a part of several passes is
//     summed on its own before it is added).
//
// Parts must be of one render: the same scene file (its hash), seed, samples per pixel,
// resolution and pixel window, each finished, with ranges that neither overlap nor leave
// a gap. The result is the part of their union: the whole render when that is 0:spp.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "render/film.h"

namespace musa {

struct RenderPart {
    std::string name;  ///< the file it came from, which errors name
    RenderRecord record;
    Film film;
    /// Whether it holds every sample of its range in every pixel.
    bool finished() const;
};

/// Reads a part (any EXR `musa render` wrote); a one-line error naming the file.
RenderPart readRenderPart(const std::string &path);

/// Merges parts as they come, in any order: each is checked when given (against the
/// first part and every range given before), kept, and added once the run of samples
/// from `origin` reaches it. A distributed render's driver holds one.
class PartMerger {
public:
    explicit PartMerger(int origin = 0) : origin_(origin) {}
    /// A one-line std::runtime_error naming the part's file if it is not of the same
    /// render, is unfinished, or overlaps a range given before (then nothing changes).
    void add(RenderPart part);
    /// Samples [origin, runEnd()) are merged (runEnd() == origin: none yet).
    int runEnd() const { return run_ ? run_->record.end() : origin_; }
    /// The merge of the run so far; null before its first part.
    const RenderPart *run() const { return run_.get(); }
    /// Parts given that the run has not reached (a gap before them).
    size_t pending() const { return pending_.size(); }
    /// The merge of every part given: a one-line error naming a part beyond a gap.
    RenderPart take();

private:
    struct Given {
        int begin, end;
        std::string name;
    };
    int origin_;
    std::unique_ptr<RenderPart> run_;
    std::vector<RenderPart> pending_;
    std::vector<Given> given_;
    std::unique_ptr<RenderPart> first_;  // the record and window every part must match (film empty)
};

/// The part of all of `parts` (in any order; at least one), by the rules above; a
/// one-line std::runtime_error naming the file at fault otherwise.
RenderPart mergeParts(std::vector<RenderPart> parts);

}  // namespace musa
