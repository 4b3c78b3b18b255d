#include "job/merge.h"
#include <algorithm>
#include <stdexcept>

namespace musa {

namespace {
std::string range(int begin, int end) { return std::to_string(begin) + ":" + std::to_string(end); }

[[noreturn]] void refuse(const RenderPart &p, const std::string &why) {
    throw std::runtime_error(p.name + ": cannot merge: " + why);
}

/// Refuses `p` unless it is of the render `q` is a part of.
void checkSameRender(const RenderPart &p, const RenderPart &q) {
    const RenderRecord &a = p.record, &b = q.record;
    if (a.sceneHash != b.sceneHash) refuse(p, "it is of another scene file than " + q.name);
    if (a.seed != b.seed) refuse(p, "its seed is " + std::to_string(a.seed) + ", " + q.name + "'s " + std::to_string(b.seed));
    if (a.targetSpp != b.targetSpp)
        refuse(p, "it is part of a " + std::to_string(a.targetSpp) + "-spp render, " + q.name + " of a " +
                      std::to_string(b.targetSpp) + "-spp one");
    if (a.fullWidth != b.fullWidth || a.fullHeight != b.fullHeight)
        refuse(p, "it is " + std::to_string(a.fullWidth) + "x" + std::to_string(a.fullHeight) + ", " + q.name + " " +
                      std::to_string(b.fullWidth) + "x" + std::to_string(b.fullHeight));
    const Film &f = p.film, &g = q.film;
    if (f.x0() != g.x0() || f.y0() != g.y0() || f.width() != g.width() || f.height() != g.height())
        refuse(p, "its pixel window differs from " + q.name + "'s (the same --crop is needed)");
}
}  // namespace

bool RenderPart::finished() const {
    return film.minCount() == uint32_t(record.rangeSpp()) && film.maxCount() == uint32_t(record.rangeSpp());
}

RenderPart readRenderPart(const std::string &path) {
    RenderPart p;
    p.name = path;
    p.film = Film::readCheckpoint(path, p.record);
    return p;
}

void PartMerger::add(RenderPart p) {
    if (!p.finished())
        refuse(p, "it is unfinished (" + std::to_string(p.film.minCount()) + " to " + std::to_string(p.film.maxCount()) +
                      " of its " + std::to_string(p.record.rangeSpp()) + " samples per pixel); finish it with --resume");
    if (first_) checkSameRender(p, *first_);
    const int begin = p.record.sampleBegin, end = p.record.end();
    if (begin < origin_)
        refuse(p, "its samples " + range(begin, end) + " start before " + std::to_string(origin_) +
                      ", where this merge starts");
    for (const Given &g : given_)
        if (begin < g.end && g.begin < end)
            refuse(p, "its samples " + range(begin, end) + " overlap " + g.name + "'s " + range(g.begin, g.end));
    if (!first_) {
        first_ = std::make_unique<RenderPart>();
        first_->name = p.name;
        first_->record = p.record;
        first_->film = Film(p.film.x0(), p.film.y0(), p.film.width(), p.film.height());
    }
    given_.push_back({begin, end, p.name});
    pending_.push_back(std::move(p));
    // Add every pending part that continues the run, in sample order.
    for (;;) {
        auto next = std::find_if(pending_.begin(), pending_.end(),
                                 [&](const RenderPart &q) { return q.record.sampleBegin == runEnd(); });
        if (next == pending_.end()) break;
        if (!run_) {
            run_ = std::make_unique<RenderPart>(std::move(*next));
        } else {
            run_->film.add(next->film);
            run_->record.sampleEnd = next->record.end();
            run_->name = "the merge of parts up to " + next->name;
        }
        pending_.erase(next);
    }
}

RenderPart PartMerger::take() {
    if (!pending_.empty()) {
        auto first = std::min_element(pending_.begin(), pending_.end(), [](const RenderPart &a, const RenderPart &b) {
            return a.record.sampleBegin < b.record.sampleBegin;
        });
        std::string before = "the start";
        for (const Given &g : given_)
            if (g.end == runEnd()) before = g.name;
        refuse(*first, "samples " + range(runEnd(), first->record.sampleBegin) + " between it and " + before +
                           " are in no part");
    }
    if (!run_) throw std::invalid_argument("merge: no parts given");
    RenderPart merged = std::move(*run_);
    run_.reset();
    return merged;
}

RenderPart mergeParts(std::vector<RenderPart> parts) {
    if (parts.empty()) throw std::invalid_argument("merge: no parts given");
    // In sample order, so that of two overlapping parts the later one is named.
    std::stable_sort(parts.begin(), parts.end(),
                     [](const RenderPart &a, const RenderPart &b) { return a.record.sampleBegin < b.record.sampleBegin; });
    const size_t n = parts.size();
    PartMerger merger(parts.front().record.sampleBegin);
    for (RenderPart &p : parts) merger.add(std::move(p));
    RenderPart merged = merger.take();
    if (n > 1) merged.name = "the merge of " + std::to_string(n) + " parts";
    return merged;
}

}  // namespace musa
