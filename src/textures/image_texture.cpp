// Image texture looked up at the hit's UV: bilinear on texel centres (or the closest
// texel), repeating (or mirrored, clamped to the edge, or black outside). UV (0,0) is the image's
// bottom-left corner.
#include <algorithm>
#include <cmath>
#include "params/names.h"
#include "params/load_context.h"
#include "textures/factories.h"

namespace musa {

ImageTexture::ImageTexture(std::shared_ptr<const Image> img, float scale, ImageSampling sampling)
    : img_(std::move(img)), scale_(scale), sampling_(sampling) {
    Color3 sum(0);
    for (const Color3 &c : img_->pixels()) sum += c;
    avg_ = sum * (scale_ / float(std::max<size_t>(1, img_->pixels().size())));
}

namespace {
/// Texel index i along an axis of n texels under the wrap mode; -1 where it is black.
int wrapIndex(long long i, int n, ImageWrap mode) {
    switch (mode) {
    case ImageWrap::Repeat: {
        long long r = i % n;
        return int(r < 0 ? r + n : r);
    }
    case ImageWrap::Mirror: {  // every other copy flipped: ... 1 0 | 0 1 ... n-1 | n-1 ... 0 | 0 ...
        long long r = i % (2LL * n);
        if (r < 0) r += 2LL * n;
        return int(r < n ? r : 2LL * n - 1 - r);
    }
    case ImageWrap::Clamp: return int(std::clamp<long long>(i, 0, n - 1));
    case ImageWrap::Black: break;
    }
    return i >= 0 && i < n ? int(i) : -1;
}
}  // namespace

Color3 ImageTexture::lookup(Vec2f uv) const {
    int w = img_->width(), h = img_->height();
    float x = uv.x * w - 0.5f, y = (1 - uv.y) * h - 0.5f;
    if (!std::isfinite(x) || !std::isfinite(y)) return Color3(0);
    // Far outside the image every mode is settled; keep the index in range of long long.
    x = std::clamp(x, -1e15f, 1e15f);
    y = std::clamp(y, -1e15f, 1e15f);
    auto texel = [&](long long i, long long j) {
        int xi = wrapIndex(i, w, sampling_.x), yj = wrapIndex(j, h, sampling_.y);
        return xi < 0 || yj < 0 ? Color3(0) : img_->at(xi, yj);
    };
    if (sampling_.nearest) return texel((long long)std::floor(x + 0.5f), (long long)std::floor(y + 0.5f)) * scale_;
    float fx = std::floor(x), fy = std::floor(y);
    float tx = x - fx, ty = y - fy;
    long long i = (long long)fx, j = (long long)fy;
    Color3 c = (texel(i, j) * (1 - tx) + texel(i + 1, j) * tx) * (1 - ty) +
               (texel(i, j + 1) * (1 - tx) + texel(i + 1, j + 1) * tx) * ty;
    return c * scale_;
}

Color3 ImageTexture::eval(const SurfaceHit &h) const { return lookup(uvPoint(h)); }

namespace {
/// A key's name in lower case with spaces and dashes as underscores (the exporter writes
/// Blender's "CLAMP").
std::string option(const Props &p, Keys keys, const char *fallback) {
    return canonicalLowerName(p.getString(keys, fallback));
}

ImageWrap readWrap(const Props &p, Keys keys, ImageWrap fallback) {
    if (!p.has(keys)) return fallback;
    std::string mode = option(p, keys, "");
    if (mode == "repeat") return ImageWrap::Repeat;
    if (mode == "mirror" || mode == "mirrored_repeat") return ImageWrap::Mirror;
    if (mode == "clamp" || mode == "extend") return ImageWrap::Clamp;
    if (mode == "black" || mode == "clip" || mode == "zero") return ImageWrap::Black;
    p.fail("unknown wrap mode \"" + p.getString(keys) + "\" (expected repeat, mirror, clamp or black)", keys);
}
}  // namespace

TextureBuildPtr createImageTexture(const Props &p, LoadContext &ctx) {
    bool raw = p.getBool({"raw"}, false);
    auto img = ctx.image(p, {"filename"}, raw);
    // What darts' exporter writes from Blender's Image Texture node.
    ImageSampling sampling;
    ImageWrap both = readWrap(p, {"wrap_mode"}, ImageWrap::Repeat);
    sampling.x = readWrap(p, {"wrap_mode_x"}, both);
    sampling.y = readWrap(p, {"wrap_mode_y"}, both);
    std::string filter = option(p, {"interpolation", "filter_type"}, "linear");
    if (filter == "closest" || filter == "nearest") {
        sampling.nearest = true;
    } else if (filter == "cubic" || filter == "smart") {
        p.warn("\"" + filter + "\" interpolation is read as linear", {"interpolation", "filter_type"});
    } else if (filter != "linear" && filter != "bilinear") {
        p.fail("unknown interpolation \"" + filter + "\" (expected linear or closest)", {"interpolation", "filter_type"});
    }
    std::string projection = option(p, {"projection"}, "flat");
    if (projection != "flat")
        p.fail("only the flat (UV) projection is supported, not \"" + projection + "\"", {"projection"});
    (void)p.getFloat({"projection_blend"}, 0);  // a blend between box projection's sides
    std::string output = option(p, {"output"}, "color");
    if (output != "color")
        p.fail("only the color output of an image is supported (images are read as RGB)", {"output"});
    return std::make_shared<ImageTexture>(img, p.getFloat({"scale"}, 1), sampling);
}

}  // namespace musa
