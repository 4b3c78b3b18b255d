// Sample generators. Each pixel sample starts from (pixel, index, seed) alone, so the
// numbers a pixel sees do not depend on which thread renders it, or in what order.
#pragma once
#include <cstdint>
#include <memory>
#include "core/rng.h"
#include "core/vector.h"

namespace musa {

class Sampler {
public:
    Sampler(int spp, uint64_t seed) : spp_(spp), seed_(seed) {}
    virtual ~Sampler() = default;
    virtual std::unique_ptr<Sampler> clone() const = 0;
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
    void startPixelSample(int x, int y, int index) override;
    float next1D() override;
    Vec2f next2D() override;

private:
    uint32_t dimHash();
    int m_ = 1, n_ = 1;
    uint32_t index_ = 0, dim_ = 0;
    uint64_t pixelHash_ = 0;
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
    void startPixelSample(int x, int y, int index) override;
    float next1D() override;
    Vec2f next2D() override;

private:
    uint32_t index_ = 0, dim_ = 0;
    uint64_t pixelHash_ = 0;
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
