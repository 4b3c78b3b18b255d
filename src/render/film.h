// The film: accumulated radiance of a pixel window (the whole image or a crop) as
// per-pixel RGB sums, sums of squares (for the variance the denoiser needs) and sample
// counts. Under a pixel filter with negative lobes a sample may have weight -1
// (render/pixel_filter.h): the sum is then signed, the pixel also keeps the count and the
// radiance sum of its negative samples, and its value is the signed sum over the signed
// count (pbrt-v4's weighted mean). Samples are added to a pixel's running sum in
// sample-index order, so the sums do not depend on how the render was split into passes
// or threads, and a render resumed from a checkpoint that stored them ends bit-identical
// to one that ran straight through.
#pragma once
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>
#include "core/image.h"

namespace musa {

/// What a film was rendered from; stored in EXR headers so a render can be resumed.
struct RenderRecord {
    uint64_t seed = 0;
    int targetSpp = 0;        ///< samples per pixel of the whole render
    std::string sceneHash;    ///< FNV-1a of the scene file's bytes, hex
    int fullWidth = 0, fullHeight = 0;  ///< camera resolution
    /// The sample indices [sampleBegin, sampleEnd) this film renders (a part of the whole
    /// render, `--samples A:B`); sampleEnd 0: to targetSpp.
    int sampleBegin = 0, sampleEnd = 0;
    int end() const { return sampleEnd > 0 ? sampleEnd : targetSpp; }
    /// Samples per pixel of a finished film of this record.
    int rangeSpp() const { return end() - sampleBegin; }
    /// Whether it is a part of the render rather than all of it.
    bool partial() const { return sampleBegin != 0 || end() != targetSpp; }
};

/// The variance of the mean of n samples (their unbiased sample variance over n), from
/// their sum and sum of squares, per channel, clamped at 0 (rounding); 0 for n < 2.
inline Color3 varianceOfMean(const Color3 &sum, const Color3 &sumSq, uint32_t n) {
    if (n < 2) return Color3(0);
    float fn = float(n);
    Color3 mean = sum / fn, v = (sumSq / fn - mean * mean) * (1 / (fn - 1));
    return Color3(std::max(v.r, 0.f), std::max(v.g, 0.f), std::max(v.b, 0.f));
}

/// A pixel's samples of weight -1 (under a filter with negative lobes): how many, and the
/// sum of their radiance.
struct NegativeSamples {
    uint32_t count = 0;
    Color3 sum = Color3(0);
};

/// One pixel's samples while they are being added: its running sums, kept in registers
/// and written back once (Film::pixel and Film::store).
struct PixelSamples {
    Color3 sum, sumSq;
    uint32_t count = 0;
    NegativeSamples negative;
    /// A sample of radiance L, of weight -1 where `negative` (a filter's negative lobe).
    void add(const Color3 &L, bool isNegative) {
        negative.count += isNegative;
        if (isNegative) {
            sum = sum - L;
            negative.sum += L;
        } else {
            sum += L;
        }
        sumSq += L * L;
        ++count;
    }
    /// A sample dropped (not finite, or negative radiance): it counts as black, of its
    /// weight, so the estimate stays consistent.
    void addBlack(bool isNegative) {
        negative.count += isNegative;
        ++count;
    }
};

class Film {
public:
    Film() = default;
    /// Window [x0, x0 + width) x [y0, y0 + height) of the camera image. Throws if it
    /// would not fit in memory.
    Film(int x0, int y0, int width, int height);

    int x0() const { return x0_; }
    int y0() const { return y0_; }
    int width() const { return width_; }
    int height() const { return height_; }
    size_t index(int px, int py) const { return size_t(py) * size_t(width_) + size_t(px); }
    Color3 &sum(size_t i) { return sum_[i]; }
    const Color3 &sum(size_t i) const { return sum_[i]; }
    Color3 &sumSq(size_t i) { return sumSq_[i]; }
    const Color3 &sumSq(size_t i) const { return sumSq_[i]; }
    uint32_t &count(size_t i) { return count_[i]; }
    uint32_t count(size_t i) const { return count_[i]; }
    /// Makes room for samples of weight -1 (a pixel filter with negative lobes), none yet.
    void allowNegativeWeights();
    bool allowsNegativeWeights() const { return !negative_.empty(); }
    /// The pixel's samples of weight -1 (none unless allowed).
    NegativeSamples negative(size_t i) const { return negative_.empty() ? NegativeSamples() : negative_[i]; }
    void setNegative(size_t i, const NegativeSamples &n) { negative_[i] = n; }
    /// Pixel i's samples so far, to add more to (PixelSamples::add) and store back.
    PixelSamples pixel(size_t i) const { return {sum_[i], sumSq_[i], count_[i], negative(i)}; }
    void store(size_t i, const PixelSamples &s) {
        sum_[i] = s.sum;
        sumSq_[i] = s.sumSq;
        count_[i] = s.count;
        if (!negative_.empty()) negative_[i] = s.negative;
    }
    /// The pixel's value: its sum over its count, or with samples of weight -1 its signed
    /// sum over its signed count (the sum holds the negative samples subtracted); black
    /// without samples. Where the weights cancel (as many negative samples as positive,
    /// which a few spp of Mitchell or Lanczos draw), the mean of its samples' radiance.
    Color3 mean(size_t i) const;
    size_t pixelCount() const { return count_.size(); }

    /// Adds samples to pixel i (sums, squares, counts, negative samples): the renderer
    /// adds each pass's samples so, and add(Film) each pixel of another film.
    void add(size_t i, const PixelSamples &s) {
        sum_[i] += s.sum;
        sumSq_[i] += s.sumSq;
        count_[i] += s.count;
        if (!negative_.empty()) {
            negative_[i].count += s.negative.count;
            negative_[i].sum += s.negative.sum;
        }
    }
    /// Adds another film's samples pixel by pixel: the film of both sample sets. The same
    /// window is required. The sums are those of one render that took this film's
    /// samples and then the other's as one pass (render/renderer.h: its pass plan).
    void add(const Film &other);
    uint32_t minCount() const;
    uint32_t maxCount() const;
    uint64_t totalSamples() const;
    /// mean() of every pixel.
    Image image() const;
    /// Per channel, the variance of each pixel's mean: the sample variance over the
    /// count, from the sums of squares (with samples of weight -1, of the signed mean to
    /// first order: the samples' spread about it over the count, divided by the squared
    /// mean weight). A pixel of one sample gets half its squared
    /// difference from its row neighbour's mean (the next pixel's, or the previous one's
    /// at the row's end), or its mean squared if it has none; a pixel of no sample, 0.
    Image varianceOfMean() const;
    /// False for a film resumed from a finished image, whose sums of squares were not
    /// stored (its variances would read as zero).
    bool hasVariance() const { return hasVariance_; }

    /// Writes every output (format by extension). EXR files carry the record in their
    /// header and, while the film is incomplete (fewer than `record.targetSpp` samples
    /// somewhere), the exact sums and per-pixel counts needed to resume.
    void write(const std::vector<std::string> &outputs, const RenderRecord &record, float exposure) const;

    /// Reads an EXR written by write(); the film's window and record come from the file.
    /// A finished image (no sums stored) resumes from mean x spp, equal up to rounding.
    static Film readCheckpoint(const std::string &path, RenderRecord &record);

private:
    /// The variance of pixel i's mean (of at least two samples).
    Color3 meanVariance(size_t i) const;
    int x0_ = 0, y0_ = 0, width_ = 0, height_ = 0;
    std::vector<Color3> sum_, sumSq_;
    bool hasVariance_ = true;
    std::vector<uint32_t> count_;
    std::vector<NegativeSamples> negative_;  // empty unless allowNegativeWeights()
};

}  // namespace musa
