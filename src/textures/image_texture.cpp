// Image texture looked up at the hit's UV: bilinear on texel centres, repeating.
// UV (0,0) is the image's bottom-left corner.
#include <cmath>
#include "scene/load_context.h"
#include "textures/factories.h"

namespace musa {

ImageTexture::ImageTexture(std::shared_ptr<const Image> img, float scale) : img_(std::move(img)), scale_(scale) {
    Color3 sum(0);
    for (const Color3 &c : img_->pixels()) sum += c;
    avg_ = sum * (scale_ / float(std::max<size_t>(1, img_->pixels().size())));
}

Color3 ImageTexture::lookup(Vec2f uv) const {
    int w = img_->width(), h = img_->height();
    float x = uv.x * w - 0.5f, y = (1 - uv.y) * h - 0.5f;
    if (!std::isfinite(x) || !std::isfinite(y)) return Color3(0);
    float fx = std::floor(x), fy = std::floor(y);
    float tx = x - fx, ty = y - fy;
    auto wrap = [](long long i, int n) { long long r = i % n; return int(r < 0 ? r + n : r); };
    int x0 = wrap((long long)fx, w), x1 = wrap((long long)fx + 1, w);
    int y0 = wrap((long long)fy, h), y1 = wrap((long long)fy + 1, h);
    Color3 c = (img_->at(x0, y0) * (1 - tx) + img_->at(x1, y0) * tx) * (1 - ty) +
               (img_->at(x0, y1) * (1 - tx) + img_->at(x1, y1) * tx) * ty;
    return c * scale_;
}

Color3 ImageTexture::eval(const SurfaceHit &h) const { return lookup(uvPoint(h)); }

TexturePtr createImageTexture(const Props &p, LoadContext &ctx) {
    bool raw = p.getBool({"raw"}, false);
    auto img = ctx.image(p, {"filename"}, raw);
    return std::make_shared<ImageTexture>(img, p.getFloat({"scale"}, 1));
}

}  // namespace musa
