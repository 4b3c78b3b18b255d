// The camera samples of one tile, as a batched integrator takes them (integrators/batch.h).
#pragma once
#include <cstdint>
#include <vector>
#include "cameras/camera.h"
#include "integrators/batch.h"

namespace musa {

/// One camera sample of a tile: its pixel (film index i, image x, y) and sample index.
struct TileSample {
    size_t i;
    int x, y;
    uint32_t index;
};

/// The camera samples of a tile for a batched integrator; their estimates are kept by id
/// (the sample's place in the one-path loop's order) until the tile is done. Each lane
/// takes a pixel of its own and its samples in index order, then the next pixel nobody has
/// taken; once every pixel is taken, lanes help with the first pixels that still have
/// samples. Which lane takes a sample changes nothing in its estimate, and the order is
/// fixed by the tile alone, so the image does not depend on the thread count.
class TileQueue final : public CameraSampleQueue {
public:
    /// `samples` in the one-path loop's order (each pixel's samples together, by index);
    /// L and negative get one entry per sample, by id.
    TileQueue(const Camera &cam, bool signedWeights, const std::vector<TileSample> &samples, std::vector<Color3> &L,
              std::vector<uint8_t> &negative);
    bool next(uint32_t lane, Sampler &sampler, Ray &ray, uint32_t &id) override;
    void finish(uint32_t id, const Color3 &L) override { L_[id] = L; }

private:
    static constexpr uint32_t kNone = UINT32_MAX;
    struct PixelRun {
        uint32_t next, end;  // the pixel's samples not yet taken: samples_[next, end)
    };
    const Camera &cam_;
    bool signed_;
    const std::vector<TileSample> &samples_;
    std::vector<Color3> &L_;
    std::vector<uint8_t> &negative_;
    std::vector<PixelRun> pixels_;
    std::vector<uint32_t> lanePixel_;  // each lane's pixel (an index into pixels_), or kNone
    uint32_t fresh_ = 0;  // pixels_[fresh_...] are taken by no lane yet
    uint32_t help_ = 0;   // pixels_[...help_) have no samples left
};

}  // namespace musa
