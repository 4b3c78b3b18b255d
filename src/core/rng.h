// PCG32 random number generator (O'Neill 2014): small state, good statistics, seekable streams.
#pragma once
#include <cstdint>
#include "core/vector.h"

namespace musa {

class PCG32 {
public:
    PCG32() { seed(0x853c49e6748fea9bULL, 0xda3e39cb94b95bdbULL); }
    PCG32(uint64_t state, uint64_t stream) { seed(state, stream); }
    void seed(uint64_t initstate, uint64_t initseq) {
        state_ = 0;
        inc_ = (initseq << 1u) | 1u;
        nextUInt();
        state_ += initstate;
        nextUInt();
    }
    uint32_t nextUInt() {
        uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
    }
    /// Uniform integer in [0, bound).
    uint32_t nextUInt(uint32_t bound) {
        uint32_t threshold = (~bound + 1u) % bound;
        for (;;) {
            uint32_t r = nextUInt();
            if (r >= threshold) return r % bound;
        }
    }
    /// Uniform float in [0, 1).
    float nextFloat() { return float(nextUInt() >> 8) * 0x1p-24f; }
    Vec2f next2D() { float a = nextFloat(); return {a, nextFloat()}; }

private:
    uint64_t state_, inc_;
};

/// 64-bit finaliser (MurmurHash3 fmix64), used to derive independent seeds.
constexpr uint64_t mixBits(uint64_t v) {
    v ^= v >> 33; v *= 0xff51afd7ed558ccdULL;
    v ^= v >> 33; v *= 0xc4ceb9fe1a85ec53ULL;
    v ^= v >> 33;
    return v;
}
constexpr uint64_t hashCombine(uint64_t a, uint64_t b) { return mixBits(a ^ (mixBits(b) + 0x9e3779b97f4a7c15ULL)); }

}  // namespace musa
