#include "samplers/sampler.h"
#include <algorithm>
#include <array>
#include <cmath>

namespace musa {

void IndependentSampler::startPixelSample(int x, int y, int index) {
    uint64_t pixel = (uint64_t(uint32_t(y)) << 32) | uint32_t(x);
    rng_.seed(hashCombine(seed_, pixel), uint64_t(index));
}

namespace sobol {

namespace {
/// The bits reversed within each byte, then the bytes (one bswap for the last two of the
/// five swap steps).
constexpr uint32_t reverseBits(uint32_t v) {
    v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
    v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
    v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
    return __builtin_bswap32(v);
}
}  // namespace

uint32_t dim0(uint32_t i) { return reverseBits(i); }

namespace {
// Direction numbers of Sobol' dimension 1: each one is the previous xor itself shifted
// right (the rows of Pascal's triangle mod 2). The point is the xor of those whose bit is
// set in the index; tabulated per byte of the index, that is four lookups instead of a
// loop over 32 unpredictable bits.
constexpr std::array<std::array<uint32_t, 256>, 4> dim1Table(bool reversed) {
    std::array<uint32_t, 32> v{};
    v[0] = 1u << 31;
    for (int k = 1; k < 32; ++k) v[size_t(k)] = v[size_t(k - 1)] ^ (v[size_t(k - 1)] >> 1);
    std::array<std::array<uint32_t, 256>, 4> t{};
    for (size_t b = 0; b < 4; ++b)
        for (uint32_t byte = 0; byte < 256; ++byte) {
            uint32_t r = 0;
            for (size_t j = 0; j < 8; ++j)
                if (byte & (1u << j)) r ^= v[8 * b + j];
            t[b][byte] = reversed ? reverseBits(r) : r;
        }
    return t;
}
// (and the same with each entry's bits reversed: reversal commutes with xor, so their xor is
// dim1's value reversed, which the scramble takes)
constexpr auto kDim1 = dim1Table(false), kDim1Reversed = dim1Table(true);
uint32_t fromTable(const std::array<std::array<uint32_t, 256>, 4> &t, uint32_t i) {
    return t[0][i & 0xff] ^ t[1][(i >> 8) & 0xff] ^ t[2][(i >> 16) & 0xff] ^ t[3][i >> 24];
}
uint32_t dim1Reversed(uint32_t i) { return fromTable(kDim1Reversed, i); }
}  // namespace

uint32_t dim1(uint32_t i) { return fromTable(kDim1, i); }

namespace {
/// Owen scrambling of the bit-reversed value r (returned in natural bit order). Laine and
/// Karras' hash permutes bits so that each depends only on less significant ones; applied
/// to the reversed bits, each bit is flipped by a function of the more significant ones: a
/// nested uniform scramble (Burley 2020's constants).
uint32_t scrambleReversed(uint32_t r, uint32_t seed) {
    r += seed;
    r ^= r * 0x6c50b47cu;
    r ^= r * 0xb82f1e52u;
    r ^= r * 0xc7afe638u;
    r ^= r * 0x8d22f6e6u;
    return reverseBits(r);
}
/// owenScramble(dim0(i), seed): dim0 is the reversed index, so no reversal is needed.
uint32_t scrambledDim0(uint32_t i, uint32_t seed) { return scrambleReversed(i, seed); }
/// owenScramble(dim1(i), seed), from the reversed table.
uint32_t scrambledDim1(uint32_t i, uint32_t seed) { return scrambleReversed(dim1Reversed(i), seed); }
}  // namespace

uint32_t owenScramble(uint32_t x, uint32_t seed) { return scrambleReversed(reverseBits(x), seed); }

}  // namespace sobol

namespace {
float toUnit(uint32_t bits) { return std::min(float(bits >> 8) * 0x1p-24f, 0x1.fffffep-1f); }

/// hashCombine(a, dim), with the inner mix of the first dimensions tabulated: every
/// number a sampler draws hashes its dimension, and the two mixes are a chain of four
/// 64-bit multiplies.
constexpr size_t kTabulatedDims = 256;
constexpr std::array<uint64_t, kTabulatedDims> dimMixTable() {
    std::array<uint64_t, kTabulatedDims> t{};
    for (size_t d = 0; d < kTabulatedDims; ++d) t[d] = mixBits(d) + 0x9e3779b97f4a7c15ULL;
    return t;
}
constexpr auto kDimMix = dimMixTable();
static_assert(mixBits(12345 ^ kDimMix[7]) == hashCombine(12345, 7), "kDimMix must follow hashCombine");
uint64_t hashDimension(uint64_t a, uint32_t dim) {
    return dim < kTabulatedDims ? mixBits(a ^ kDimMix[dim]) : hashCombine(a, dim);
}
}  // namespace

void SobolSampler::startPixelSample(int x, int y, int index) {
    uint64_t pixel = (uint64_t(uint32_t(y)) << 32) | uint32_t(x);
    pixelHash_ = hashCombine(seed_ ^ 0x50b01u, pixel);
    index_ = uint32_t(index);
    reversedIndex_ = sobol::dim0(index_);
    dim_ = 0;
}

// The three 32-bit scramble seeds of a dimension (index shuffle, x, y) come from one
// 64-bit hash of (pixel, dimension) and one more mix of it.
void SobolSampler::seeds(uint32_t dim, uint64_t &d, uint32_t &e) const {
    d = hashDimension(pixelHash_, dim);
    e = uint32_t(mixBits(d));
}

Vec2f SobolSampler::next2D() {
    uint64_t d;
    uint32_t e;
    seeds(dim_++, d, e);
    uint32_t i = sobol::scrambleReversed(reversedIndex_, uint32_t(d));
    return {toUnit(sobol::scrambledDim0(i, uint32_t(d >> 32))), toUnit(sobol::scrambledDim1(i, e))};
}

float SobolSampler::next1D() {
    const uint64_t d = hashDimension(pixelHash_, dim_++);  // (its first two seeds)
    uint32_t i = sobol::scrambleReversed(reversedIndex_, uint32_t(d));
    return toUnit(sobol::scrambledDim0(i, uint32_t(d >> 32)));
}

namespace {
/// The bits of x (< 2^16) moved to the even positions.
uint32_t spreadBits(uint32_t x) {
    x = (x | (x << 8)) & 0x00ff00ffu;
    x = (x | (x << 4)) & 0x0f0f0f0fu;
    x = (x | (x << 2)) & 0x33333333u;
    x = (x | (x << 1)) & 0x55555555u;
    return x;
}

/// The 24 permutations of a base-4 digit.
constexpr uint8_t kDigitPermutations[24][4] = {
    {0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 1, 3}, {0, 2, 3, 1}, {0, 3, 2, 1}, {0, 3, 1, 2}, {1, 0, 2, 3}, {1, 0, 3, 2},
    {1, 2, 0, 3}, {1, 2, 3, 0}, {1, 3, 2, 0}, {1, 3, 0, 2}, {2, 1, 0, 3}, {2, 1, 3, 0}, {2, 0, 1, 3}, {2, 0, 3, 1},
    {2, 3, 0, 1}, {2, 3, 1, 0}, {3, 1, 2, 0}, {3, 1, 0, 2}, {3, 2, 1, 0}, {3, 2, 0, 1}, {3, 0, 2, 1}, {3, 0, 1, 2}};
}  // namespace

void ZSobolSampler::startPixelSample(int x, int y, int index) {
    prefixes_.enter(x, y, spp_, seed_);
    log2Spp_ = log2Ceil(spp_);
    const int k = std::min(8, (32 - log2Spp_) / 2);  // block side 2^k pixels
    const uint32_t mask = (1u << k) - 1, ux = uint32_t(x), uy = uint32_t(y);
    blockHash_ = hashCombine(seed_ ^ 0x25b01u, (uint64_t(uy >> k) << 32) | (ux >> k));
    index_ = ((spreadBits(ux & mask) | (spreadBits(uy & mask) << 1)) << log2Spp_) | uint32_t(index);
    bits_ = 2 * k + log2Spp_;
    dim_ = 0;
}

uint32_t ZSobolSampler::permuteDigits(uint64_t salt, int lo, int hi) const {
    // Each digit is permuted by a hash of the (original) digits above it, so a run of
    // indices sharing those digits stays a run: pixels keep aligned runs of samples.
    const int odd = log2Spp_ & 1;
    uint32_t r = 0;
    for (int i = hi; i >= lo; --i) {
        const int shift = 2 * i - odd;
        const uint32_t digit = (index_ >> shift) & 3u;
        const uint64_t higher = uint64_t(index_) >> (shift + 2);
        r |= uint32_t(kDigitPermutations[(mixBits(higher ^ salt) >> 24) % 24][digit]) << shift;
    }
    return r;
}

uint32_t ZSobolSampler::permutedIndex(uint32_t dim) {
    // Base-4 digits from the top; with an odd log2(spp) the lowest digit is a single bit.
    // Digits from `pixel` up are the Morton code's, below it the sample number's.
    const int odd = log2Spp_ & 1, top = (bits_ + 1) / 2 - 1, pixel = (log2Spp_ + odd) / 2;
    const uint64_t salt = blockHash_ ^ (0x55555555ull * dim);
    uint32_t r;
    if (const uint32_t *kept = prefixes_.find(dim)) {
        r = *kept;
    } else {
        r = permuteDigits(salt, pixel, top);
        prefixes_.put(dim, r);
    }
    r |= permuteDigits(salt, odd, pixel - 1);
    if (odd) r |= (index_ & 1u) ^ uint32_t(mixBits((uint64_t(index_) >> 1) ^ salt) & 1u);
    return r;
}

Vec2f ZSobolSampler::next2D() {
    uint32_t d = dim_;
    dim_ += 2;
    uint32_t i = permutedIndex(d);
    uint64_t h = hashDimension(blockHash_, d);
    return {toUnit(sobol::scrambledDim0(i, uint32_t(h))), toUnit(sobol::scrambledDim1(i, uint32_t(h >> 32)))};
}

float ZSobolSampler::next1D() {
    uint32_t d = dim_++;
    return toUnit(sobol::scrambledDim0(permutedIndex(d), uint32_t(hashDimension(blockHash_, d))));
}

namespace cmj {

uint32_t permute(uint32_t i, uint32_t l, uint32_t p) {
    if (l <= 1) return 0;
    uint32_t w = l - 1;
    w |= w >> 1; w |= w >> 2; w |= w >> 4; w |= w >> 8; w |= w >> 16;
    do {  // cycle-walking over the next power of two
        i ^= p; i *= 0xe170893d; i ^= p >> 16; i ^= (i & w) >> 4; i ^= p >> 8; i *= 0x0929eb3f;
        i ^= p >> 23; i ^= (i & w) >> 1; i *= 1 | p >> 27; i *= 0x6935fa69; i ^= (i & w) >> 11;
        i *= 0x74dcb303; i ^= (i & w) >> 2; i *= 0x9e501cc3; i ^= (i & w) >> 2; i *= 0xc860a3df;
        i &= w; i ^= i >> 5;
    } while (i >= l);
    return (i + p) % l;
}

float randFloat(uint32_t i, uint32_t p) {
    i ^= p; i ^= i >> 17; i ^= i >> 10; i *= 0xb36534e5; i ^= i >> 12; i ^= i >> 21; i *= 0x93fc4795;
    i ^= 0xdf6e307f; i ^= i >> 17; i *= 1 | p >> 18;
    return float(i >> 8) * 0x1p-24f;
}

Vec2f sample2D(uint32_t s, int m, int n, uint32_t p) {
    uint32_t N = uint32_t(m * n);
    s = permute(s, N, p * 0x51633e2d);
    uint32_t sx = permute(s % m, m, p * 0xa511e9b3);
    uint32_t sy = permute(s / m, n, p * 0x63d83595);
    float jx = randFloat(s, p * 0xa399d265), jy = randFloat(s, p * 0x711ad6a5);
    float x = (float(s % m) + (float(sy) + jx) / n) / m;
    float y = (float(s / m) + (float(sx) + jy) / m) / n;
    return {std::min(x, 0x1.fffffep-1f), std::min(y, 0x1.fffffep-1f)};
}

}  // namespace cmj

CMJSampler::CMJSampler(int spp, uint64_t seed) : Sampler(spp, seed) {}

void CMJSampler::startPixelSample(int x, int y, int index) {
    m_ = std::max(1, int(std::sqrt(double(spp_))));
    n_ = (spp_ + m_ - 1) / m_;
    uint64_t pixel = (uint64_t(uint32_t(y)) << 32) | uint32_t(x);
    pixelHash_ = hashCombine(seed_, pixel);
    index_ = uint32_t(index);
    dim_ = 0;
}

uint32_t CMJSampler::dimHash() { return uint32_t(hashDimension(pixelHash_, dim_++)); }

Vec2f CMJSampler::next2D() {
    // With N = m*n >= spp, the first spp samples of the pattern are used; when spp is
    // not a product m*n a few strata stay empty, which keeps the estimate unbiased.
    return cmj::sample2D(index_, m_, n_, dimHash());
}

float CMJSampler::next1D() {
    uint32_t p = dimHash();
    uint32_t N = uint32_t(spp_);
    uint32_t s = cmj::permute(index_, N, p * 0x68bc21eb);
    return std::min((float(s) + cmj::randFloat(index_, p * 0x02e5be93)) / float(N), 0x1.fffffep-1f);
}

}  // namespace musa
