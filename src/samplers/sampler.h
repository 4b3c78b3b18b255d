// Sample generators. Each pixel sample starts from (pixel, index, seed) alone, so the
// numbers a pixel sees do not depend on which thread renders it, or in what order.
#pragma once
#include <cstdint>
#include <memory>
#include "core/rng.h"
#include "core/vector.h"

namespace musa {

/// The seed of every render that names none (--seed, RenderSettings::seed): darts' 53.
constexpr uint64_t kDefaultSeed = 53;

class Sampler {
public:
    Sampler(int spp, uint64_t seed) : spp_(spp), seed_(seed) {}
    virtual ~Sampler() = default;
    virtual std::unique_ptr<Sampler> clone() const = 0;
    /// The scene-format type name.
    virtual const char *name() const = 0;
    /// Whether this sampler set to `spp` would give each sample index the numbers it gives
    /// now (false where the pattern depends on spp): a resumed render extends cleanly.
    virtual bool samePatternAt(int spp) const { (void)spp; return true; }
    /// Begins sample `index` (< spp) of pixel (x, y).
    virtual void startPixelSample(int x, int y, int index) = 0;
    virtual float next1D() = 0;
    virtual Vec2f next2D() = 0;
    int samplesPerPixel() const { return spp_; }
    void setSamplesPerPixel(int spp) { spp_ = spp; }
    uint64_t seed() const { return seed_; }
    void setSeed(uint64_t s) { seed_ = s; }

protected:
    int spp_;
    uint64_t seed_;
};

/// Uniform random numbers (PCG32), one stream per pixel sample.
class IndependentSampler final : public Sampler {
public:
    using Sampler::Sampler;
    std::unique_ptr<Sampler> clone() const override { return std::make_unique<IndependentSampler>(*this); }
    const char *name() const override { return "independent"; }
    void startPixelSample(int x, int y, int index) override;
    float next1D() override { return rng_.nextFloat(); }
    Vec2f next2D() override { return rng_.next2D(); }

private:
    PCG32 rng_;
};

/// Correlated multi-jittered sampling (Kensler 2013): every 2D dimension of a pixel's
/// spp samples is a CMJ pattern (stratified in 2D and in both 1D projections), each
/// dimension with its own permutation; 1D dimensions are jittered permutations.
class CMJSampler final : public Sampler {
public:
    CMJSampler(int spp, uint64_t seed);
    std::unique_ptr<Sampler> clone() const override { return std::make_unique<CMJSampler>(*this); }
    const char *name() const override { return "cmj"; }
    bool samePatternAt(int spp) const override { return spp == spp_; }
    void startPixelSample(int x, int y, int index) override;
    float next1D() override;
    Vec2f next2D() override;

private:
    uint32_t dimHash();
    int m_ = 1, n_ = 1;
    uint32_t index_ = 0, dim_ = 0;
    uint64_t pixelHash_ = 0;
};

/// Values a sampler computes per dimension that are the same for every sample of a pixel,
/// kept for the first N dimensions while the renderer stays on one pixel. An entry is valid
/// when its stamp is the current one; the stamp changes with the pixel, spp or seed.
template <class T, uint32_t N = 64>
class PerPixelCache {
public:
    /// Begins a sample of pixel (x, y); true if that starts a new pixel (or spp or seed).
    bool enter(int x, int y, int spp, uint64_t seed) {
        if (x == x_ && y == y_ && spp == spp_ && seed == seed_) return false;
        ++stamp_;
        x_ = x, y_ = y, spp_ = spp, seed_ = seed;
        return true;
    }
    /// The value kept for `dim` in this pixel, or nullptr.
    const T *find(uint32_t dim) const { return dim < N && stamps_[dim] == stamp_ ? &values_[dim] : nullptr; }
    void put(uint32_t dim, const T &v) {
        if (dim < N) values_[dim] = v, stamps_[dim] = stamp_;
    }

private:
    T values_[N] = {};
    uint64_t stamps_[N] = {};
    uint64_t stamp_ = 1, seed_ = 0;
    int x_ = -1, y_ = -1, spp_ = 0;
};

/// Owen-scrambled Sobol' points (Burley 2020, "Practical Hash-based Owen Scrambling"):
/// every 2D dimension of a pixel's samples is the (0,2)-sequence formed by Sobol'
/// dimensions 0 and 1, with its own hash-based nested uniform (Owen) scramble of each
/// coordinate and its own Owen-scrambled shuffle of the sample index; 1D dimensions are
/// the scrambled, shuffled van der Corput sequence. With 2^m spp every 2D dimension is a
/// (0,m,2)-net (one point in every elementary interval of area 2^-m) and every 1D
/// dimension has one point per stratum; the padding decorrelates the dimensions. Any
/// spp works; powers of two are best. Sample indices beyond spp are valid too, so a
/// resumed or extended render continues the same sequence.
class SobolSampler final : public Sampler {
public:
    using Sampler::Sampler;
    std::unique_ptr<Sampler> clone() const override { return std::make_unique<SobolSampler>(*this); }
    const char *name() const override { return "sobol"; }
    void startPixelSample(int x, int y, int index) override;
    float next1D() override;
    Vec2f next2D() override;

private:
    /// The scramble seeds of dimension `dim` for the current pixel: the hash of (pixel,
    /// dimension) and one more mix of it, computed afresh for every number. A per-pixel
    /// cache of them (1.5 kB per sampler, 384 kB for a batch's 256 lanes) saved nothing
    /// measurable once the batched renderer kept its lanes on their pixels, and before
    /// that its misses took a quarter of the render's time. (Nor did computing four
    /// dimensions at a time, to overlap their chains of multiplies: the draws a path never
    /// takes cost what the overlap saved.)
    void seeds(uint32_t dim, uint64_t &d, uint32_t &e) const;
    uint32_t index_ = 0, reversedIndex_ = 0, dim_ = 0;
    uint64_t pixelHash_ = 0;
};

/// pbrt-v4's ZSobolSampler (after Ahmed and Wonka 2020, "Screen-space blue-noise diffusion
/// of Monte Carlo sampling error via hierarchical ordering of pixels"): one Owen-scrambled
/// Sobol' sequence serves a whole block of pixels. A sample's index is the pixel's Morton
/// code within the block followed by the sample number, and its base-4 digits are
/// permuted, per dimension, by a hash of the digits above them. Each pixel gets an aligned
/// run of 2^m indices (spp rounded up to 2^m), so its samples are the same kind of net as
/// `SobolSampler`'s; aligned 2x2, 4x4, ... groups of pixels together form coarser nets, so
/// neighbouring pixels' errors differ and the noise is spread as blue noise. Blocks are
/// 256x256 pixels (smaller above 65536 spp, so that the index fits 32 bits), decorrelated
/// by hashing. The pattern depends on 2^m: indices must stay below it, and a render
/// resumed at another spp is not stratified with its earlier samples.
class ZSobolSampler final : public Sampler {
public:
    using Sampler::Sampler;
    std::unique_ptr<Sampler> clone() const override { return std::make_unique<ZSobolSampler>(*this); }
    const char *name() const override { return "zsobol"; }
    bool samePatternAt(int spp) const override { return log2Ceil(spp) == log2Ceil(spp_); }
    void startPixelSample(int x, int y, int index) override;
    float next1D() override;
    Vec2f next2D() override;

private:
    static int log2Ceil(int n) { return n <= 1 ? 0 : 32 - __builtin_clz(uint32_t(n - 1)); }
    /// The Sobol' index of this sample in dimension `dim`: the digit-permuted index_.
    uint32_t permutedIndex(uint32_t dim);
    /// Permutes the base-4 digits i = lo..hi of index_ (digit i starts at bit 2i - odd).
    uint32_t permuteDigits(uint64_t salt, int lo, int hi) const;
    uint32_t index_ = 0, dim_ = 0;  // index_ = Morton code in block << log2Spp_ | sample
    int log2Spp_ = 0, bits_ = 0;
    uint64_t blockHash_ = 0;
    // The permuted digits of the Morton code are the same for every sample of a pixel: of
    // the ~11 digits hashed per dimension at 64 spp, 8 are the pixel's.
    PerPixelCache<uint32_t> prefixes_;
};

namespace sobol {
/// Sobol' dimension 0 (bit-reversed index) and dimension 1, as 32-bit fractions.
uint32_t dim0(uint32_t i);
uint32_t dim1(uint32_t i);
/// Nested uniform scramble of the bits of x (most significant first), keyed by seed.
uint32_t owenScramble(uint32_t x, uint32_t seed);
}  // namespace sobol

namespace cmj {
/// Kensler's hashed permutation of i in [0, l) selected by p.
uint32_t permute(uint32_t i, uint32_t l, uint32_t p);
/// Hashed uniform float in [0, 1) for (i, p).
float randFloat(uint32_t i, uint32_t p);
/// Sample s of an N = m*n CMJ pattern selected by p.
Vec2f sample2D(uint32_t s, int m, int n, uint32_t p);
}  // namespace cmj

}  // namespace musa
