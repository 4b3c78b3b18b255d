#include "core/perlin.h"
#include <array>
#include <cmath>
#include "core/rng.h"

namespace musa {

namespace {

struct Permutation {
    std::array<int, 512> p;
    Permutation() {
        std::array<int, 256> base;
        for (int i = 0; i < 256; ++i) base[i] = i;
        PCG32 rng(0x5eed5eedULL, 17);  // fixed: noise must be the same on every run
        for (int i = 255; i > 0; --i) std::swap(base[i], base[rng.nextUInt(uint32_t(i + 1))]);
        for (int i = 0; i < 512; ++i) p[i] = base[i & 255];
    }
};
const Permutation kPerm;

inline float fade(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }

// The 12 cube-edge gradient directions (4 of them repeated to fill 16), as Perlin's
// improved noise picks them from a hash's low 4 bits: u +- v with u, v two of x, y, z.
// A table, not his branches: the hash is random, so they would be mispredicted.
struct Gradient {
    float x, y, z, pad;  // (16 bytes: an entry is one aligned load away)
};
constexpr std::array<Gradient, 16> kGradients = [] {
    std::array<Gradient, 16> g{};
    for (int h = 0; h < 16; ++h) {
        float c[3] = {0, 0, 0};  // the coefficients of x, y, z
        int u = h < 8 ? 0 : 1, v = h < 4 ? 1 : (h == 12 || h == 14 ? 0 : 2);
        c[u] += (h & 1) ? -1 : 1;
        c[v] += (h & 2) ? -1 : 1;
        g[size_t(h)] = {c[0], c[1], c[2], 0};
    }
    return g;
}();

/// The gradient's dot product with (x, y, z): +-u +- v exactly (the third product is 0).
inline float grad(int hash, float x, float y, float z) {
    const Gradient &g = kGradients[size_t(hash & 15)];
    return g.x * x + g.y * y + g.z * z;
}

}  // namespace

float perlinNoise(const Vec3f &pt) {
    float fx = std::floor(pt.x), fy = std::floor(pt.y), fz = std::floor(pt.z);
    int X = int(int64_t(fx) & 255), Y = int(int64_t(fy) & 255), Z = int(int64_t(fz) & 255);
    float x = pt.x - fx, y = pt.y - fy, z = pt.z - fz;
    float u = fade(x), v = fade(y), w = fade(z);
    const auto &p = kPerm.p;
    int A = p[X] + Y, AA = p[A] + Z, AB = p[A + 1] + Z;
    int B = p[X + 1] + Y, BA = p[B] + Z, BB = p[B + 1] + Z;
    float r = lerp(w,
                   lerp(v, lerp(u, grad(p[AA], x, y, z), grad(p[BA], x - 1, y, z)),
                        lerp(u, grad(p[AB], x, y - 1, z), grad(p[BB], x - 1, y - 1, z))),
                   lerp(v, lerp(u, grad(p[AA + 1], x, y, z - 1), grad(p[BA + 1], x - 1, y, z - 1)),
                        lerp(u, grad(p[AB + 1], x, y - 1, z - 1), grad(p[BB + 1], x - 1, y - 1, z - 1))));
    return clamp(r, -1, 1);
}

float turbulence(const Vec3f &p, int octaves) {
    float sum = 0, weight = 1;
    Vec3f q = p;
    for (int i = 0; i < octaves; ++i) {
        sum += weight * std::abs(perlinNoise(q));
        weight *= 0.5f;
        q = q * 2.0f;
    }
    return sum;
}

float fbm(const Vec3f &p, int octaves, float gain, float lacunarity) {
    float sum = 0, amp = 1;
    Vec3f q = p;
    for (int i = 0; i < octaves; ++i) {
        sum += amp * perlinNoise(q);
        amp *= gain;
        q = q * lacunarity;
    }
    return sum;
}

}  // namespace musa
