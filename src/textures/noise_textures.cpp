// Procedural noise textures in texture space (placed by `transform`). Each computes a
// scalar in [0, 1] and shows it as lerp(low, high, value):
//   noise       0.5 (1 + perlin(scale p))
//   fbm         0.5 (1 + sum_i gain^i perlin(scale lacunarity^i p) / sum_i gain^i)
//   turbulence  sum_i gain^i |perlin(scale lacunarity^i p)| / sum_i gain^i
#include "core/perlin.h"
#include "params/load_context.h"
#include "textures/factories.h"

namespace musa {

namespace {

struct Octaves {
    int octaves = 6;
    float lacunarity = 2, gain = 0.5f, scale = 1;
    float norm() const {
        float n = 0, a = 1;
        for (int i = 0; i < octaves; ++i, a *= gain) n += a;
        return n;
    }
};

Octaves readOctaves(const Props &p, int defaultOctaves) {
    Octaves o;
    o.octaves = p.getInt({"octaves"}, defaultOctaves);
    if (o.octaves < 1 || o.octaves > 16) p.fail("expected octaves between 1 and 16", {"octaves"});
    o.lacunarity = p.getPositive({"lacunarity"}, 2);
    o.gain = p.getPositive({"gain", "persistence"}, 0.5f);
    if (o.gain >= 1.5f) p.fail("expected a gain below 1.5", {"gain", "persistence"});
    o.scale = p.getPositive({"scale", "frequency"}, 1);
    return o;
}

enum class Kind { Noise, Fbm, Turbulence };

class NoiseTexture final : public Texture {
public:
    NoiseTexture(Kind k, Octaves o, TexturePtr low, TexturePtr high)
        : kind_(k), o_(o), inv_(1 / o.norm()), low_(low), high_(high) {}
    Color3 eval(const SurfaceHit &h) const override { return lerp(value(solidPoint(h)), low_->eval(h), high_->eval(h)); }
    Color3 average() const override { return (low_->average() + high_->average()) * 0.5f; }

    float value(const Vec3f &p) const {
        Vec3f q = p * o_.scale;
        switch (kind_) {
            case Kind::Noise: return 0.5f * (1 + perlinNoise(q));
            case Kind::Fbm: return clamp(0.5f * (1 + fbm(q, o_.octaves, o_.gain, o_.lacunarity) * inv_), 0, 1);
            case Kind::Turbulence: {
                float sum = 0, a = 1;
                for (int i = 0; i < o_.octaves; ++i, a *= o_.gain, q = q * o_.lacunarity) sum += a * std::abs(perlinNoise(q));
                return clamp(sum * inv_, 0, 1);
            }
        }
        return 0;
    }

private:
    Kind kind_;
    Octaves o_;
    float inv_;
    TexturePtr low_, high_;
};

TextureBuildPtr make(Kind k, const Props &p, LoadContext &ctx, int octaves) {
    Octaves o = readOctaves(p, octaves);
    if (k == Kind::Noise) o.octaves = 1;
    return std::make_shared<NoiseTexture>(k, o, ctx.texture(p, {"low", "color_a", "a"}, Color3(0)),
                                          ctx.texture(p, {"high", "color_b", "b"}, Color3(1)));
}

}  // namespace

TextureBuildPtr createNoiseTexture(const Props &p, LoadContext &ctx) {
    p.ignore({"octaves"});
    return make(Kind::Noise, p, ctx, 1);
}
TextureBuildPtr createFbmTexture(const Props &p, LoadContext &ctx) { return make(Kind::Fbm, p, ctx, 6); }
TextureBuildPtr createTurbulenceTexture(const Props &p, LoadContext &ctx) { return make(Kind::Turbulence, p, ctx, 6); }

}  // namespace musa
