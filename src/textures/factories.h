// Factories of the built-in textures (listed in textures/registry.cpp).
#pragma once
#include "core/image.h"
#include "params/props.h"
#include "textures/texture.h"

namespace musa {

class LoadContext;

/// How an image is read between and beyond its texels. Beyond [0, 1]: the image repeats,
/// its edge texels extend, or it is black.
enum class ImageWrap { Repeat, Mirror, Clamp, Black };
struct ImageSampling {
    ImageWrap x = ImageWrap::Repeat, y = ImageWrap::Repeat;
    bool nearest = false;  ///< the closest texel, not bilinear
};

class ImageTexture final : public Texture {
public:
    ImageTexture(std::shared_ptr<const Image> img, float scale = 1, ImageSampling sampling = ImageSampling());
    Color3 eval(const SurfaceHit &h) const override;
    Color3 average() const override { return avg_; }
    /// Value at a UV with placement already applied.
    Color3 lookup(Vec2f uv) const;

private:
    std::shared_ptr<const Image> img_;
    float scale_;
    ImageSampling sampling_;
    Color3 avg_;
};

TextureBuildPtr createConstantTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createCheckerTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createCheckerboardTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createVertexColorTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createMarbleTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createImageTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createFresnelTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createNoiseTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createFbmTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createTurbulenceTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createWoodTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createMixTexture(const Props &p, LoadContext &ctx);
TextureBuildPtr createScaleTexture(const Props &p, LoadContext &ctx);

}  // namespace musa
