#include "render/tile_queue.h"

namespace musa {

TileQueue::TileQueue(const Camera &cam, bool signedWeights, const std::vector<TileSample> &samples,
                     std::vector<Color3> &L, std::vector<uint8_t> &negative)
    : cam_(cam), signed_(signedWeights), samples_(samples), L_(L), negative_(negative) {
    for (uint32_t j = 0; j < samples_.size(); ++j)
        if (j == 0 || samples_[j].i != samples_[j - 1].i) pixels_.push_back({j, j});
    for (size_t p = 0; p < pixels_.size(); ++p)
        pixels_[p].end = p + 1 < pixels_.size() ? pixels_[p + 1].next : uint32_t(samples_.size());
}

bool TileQueue::next(uint32_t lane, Sampler &sampler, Ray &ray, uint32_t &id) {
    if (lane >= lanePixel_.size()) lanePixel_.resize(lane + 1, kNone);
    uint32_t &p = lanePixel_[lane];
    if (p == kNone || pixels_[p].next == pixels_[p].end) {
        if (fresh_ < pixels_.size()) {
            p = fresh_++;
        } else {
            while (help_ < pixels_.size() && pixels_[help_].next == pixels_[help_].end) ++help_;
            if (help_ == pixels_.size()) return false;
            p = help_;
        }
    }
    const uint32_t j = pixels_[p].next++;
    const TileSample &t = samples_[j];
    sampler.startPixelSample(t.x, t.y, int(t.index));
    bool negative = false;
    Vec2f filmPos = signed_ ? cam_.filter().filmPosition(t.x, t.y, sampler.next2D(), negative)
                            : cam_.filter().filmPosition(t.x, t.y, sampler.next2D());
    Vec2f lens = sampler.next2D();
    ray = cam_.generateRay(filmPos, lens);
    negative_[j] = negative;
    id = j;
    return true;
}

}  // namespace musa
