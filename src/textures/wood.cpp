// Wood: growth rings around an axis (texture-space y through the origin, or `axis`),
// perturbed by fBm so they are not perfect circles, with fine grain along the axis.
//   r     = distance from the axis + distortion * fbm(p * noise_scale)
//   ring  = fract(r * ring_frequency); profile = smooth early/late wood transition
//   value = profile, darkened by grain streaks; colour = lerp(light, dark, value)
#include "core/frame.h"
#include "core/perlin.h"
#include "params/load_context.h"
#include "textures/factories.h"

namespace musa {

namespace {
class WoodTexture final : public Texture {
public:
    WoodTexture(TexturePtr light, TexturePtr dark, Vec3f axis, float freq, float distortion, float noiseScale,
                float grain, float sharpness)
        : light_(light), dark_(dark), frame_(normalize(axis)), freq_(freq), distortion_(distortion),
          noiseScale_(noiseScale), grain_(grain), sharpness_(sharpness) {}

    float value(const Vec3f &p) const {
        Vec3f l = frame_.toLocal(p);  // axis along local z
        float r = std::sqrt(l.x * l.x + l.y * l.y);
        r += distortion_ * fbm(p * noiseScale_, 4);
        float ring = r * freq_;
        ring -= std::floor(ring);
        // Early wood (light) grows slowly into late wood (dark), then a sharp boundary.
        float profile = std::pow(ring, sharpness_);
        // Grain: thin streaks along the axis (noise stretched 40x along it).
        float g = 0.5f * (1 + perlinNoise(Vec3f(l.x * 60 * noiseScale_, l.y * 60 * noiseScale_, l.z * 1.5f * noiseScale_)));
        return clamp(profile * (1 - grain_) + grain_ * g * profile + grain_ * 0.3f * g, 0, 1);
    }
    Color3 eval(const SurfaceHit &h) const override { return lerp(value(solidPoint(h)), light_->eval(h), dark_->eval(h)); }
    Color3 average() const override { return (light_->average() * 0.6f + dark_->average() * 0.4f); }

private:
    TexturePtr light_, dark_;
    Frame frame_;
    float freq_, distortion_, noiseScale_, grain_, sharpness_;
};
}  // namespace

TextureBuildPtr createWoodTexture(const Props &p, LoadContext &ctx) {
    Vec3f axis = p.getVec3({"axis"}, Vec3f(0, 1, 0));
    if (!(length(axis) > 0)) p.fail("expected a non-zero axis", {"axis"});
    return std::make_shared<WoodTexture>(
        ctx.texture(p, {"light", "color_a"}, Color3(0.78f, 0.56f, 0.33f)),
        ctx.texture(p, {"dark", "color_b"}, Color3(0.42f, 0.24f, 0.11f)), axis, p.getPositive({"ring_frequency", "rings"}, 12),
        p.getPositive({"distortion"}, 0.03f, true), p.getPositive({"noise_scale"}, 4), p.getPositive({"grain"}, 0.3f, true),
        p.getPositive({"sharpness"}, 3));
}

}  // namespace musa
