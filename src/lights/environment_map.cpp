#include "lights/environment_map.h"
#include <cmath>

namespace musa {

EnvironmentMap::EnvironmentMap(std::shared_ptr<const Image> image, float scale, const Transform &toWorld)
    : image_(std::move(image)), scale_(scale), toWorld_(toWorld), toLocal_(toWorld.inverse()) {
    int w = image_->width(), h = image_->height();
    std::vector<float> lum(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float l = image_->at(x, y).luminance();
            lum[size_t(y) * w + x] = std::isfinite(l) && l > 0 ? l : 0;
        }
    std::vector<float> weights(size_t(w) * h);
    for (int y = 0; y < h; ++y) {
        float sinTheta = std::sin(kPi * (y + 0.5f) / h);
        for (int x = 0; x < w; ++x) {
            // The bilinear lookup inside this texel's cell reads its 3x3 neighbourhood.
            float m = 0;
            for (int dy = -1; dy <= 1; ++dy) {
                int yy = std::clamp(y + dy, 0, h - 1);
                for (int dx = -1; dx <= 1; ++dx) m = std::max(m, lum[size_t(yy) * w + size_t((x + dx + w) % w)]);
            }
            weights[size_t(y) * w + x] = m * sinTheta;
            totalLuminance_ += double(lum[size_t(y) * w + x]) * sinTheta * (2 * M_PI / w) * (M_PI / h);
        }
    }
    dist_ = Distribution2D(weights, w, h);
}

Vec2f EnvironmentMap::directionToUV(const Vec3f &d) {
    float u = std::atan2(d.x, -d.z) * kInv2Pi;
    u -= std::floor(u);
    if (u >= 1) u = 0;
    float v = std::acos(clamp(d.y, -1, 1)) * kInvPi;
    return {u, v};
}

Vec3f EnvironmentMap::uvToDirection(Vec2f uv) {
    float phi = 2 * kPi * uv.x, theta = kPi * uv.y;
    float st = std::sin(theta);
    return {st * std::sin(phi), std::cos(theta), -st * std::cos(phi)};
}

Color3 EnvironmentMap::lookup(Vec2f uv) const {
    int w = image_->width(), h = image_->height();
    float x = uv.x * w - 0.5f, y = uv.y * h - 0.5f;
    float fx = std::floor(x), fy = std::floor(y);
    float tx = x - fx, ty = y - fy;
    int x0 = ((int(fx) % w) + w) % w, x1 = (x0 + 1) % w;
    int y0 = std::clamp(int(fy), 0, h - 1), y1 = std::clamp(int(fy) + 1, 0, h - 1);
    Color3 c = (image_->at(x0, y0) * (1 - tx) + image_->at(x1, y0) * tx) * (1 - ty) +
               (image_->at(x0, y1) * (1 - tx) + image_->at(x1, y1) * tx) * ty;
    return c * scale_;
}

Color3 EnvironmentMap::Le(const Vec3f &dir) const {
    Vec3f d = toLocal_.vector(dir);
    float l = length(d);
    if (!(l > 0)) return Color3(0);
    return lookup(directionToUV(d / l));
}

bool EnvironmentMap::sample(const Vec3f &, Vec2f u, float, LightSample &s) const {
    float pdfUV;
    Vec2f uv = dist_.sample(u, &pdfUV);
    if (!(pdfUV > 0)) return false;
    Vec3f dl = uvToDirection(uv);
    float sinTheta = safeSqrt(1 - dl.y * dl.y);
    if (!(sinTheta > 1e-6f)) return false;
    s.wi = normalize(toWorld_.vector(dl));
    s.pdf = pdfUV / (2 * kPi * kPi * sinTheta);
    s.L = lookup(uv);
    s.dist = INFINITY;
    s.delta = false;
    return true;
}

float EnvironmentMap::pdf(const Vec3f &, const Vec3f &wi, const SurfaceHit *) const {
    Vec3f d = toLocal_.vector(wi);
    float l = length(d);
    if (!(l > 0)) return 0;
    d = d / l;
    float sinTheta = safeSqrt(1 - d.y * d.y);
    if (!(sinTheta > 1e-6f)) return 0;
    return dist_.pdf(directionToUV(d)) / (2 * kPi * kPi * sinTheta);
}

float EnvironmentMap::power() const { return float(totalLuminance_) * scale_ * kPi * radius_ * radius_; }

Image EnvironmentMap::pdfImage() const {
    int w = image_->width(), h = image_->height();
    Image out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Vec2f uv((x + 0.5f) / w, (y + 0.5f) / h);
            float sinTheta = std::sin(kPi * uv.y);
            out.at(x, y) = Color3(dist_.pdf(uv) / (2 * kPi * kPi * sinTheta));
        }
    return out;
}

}  // namespace musa
