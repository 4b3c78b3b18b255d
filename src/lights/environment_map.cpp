#include "lights/environment_map.h"
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace musa {

EnvironmentMap::EnvironmentMap(std::shared_ptr<const Image> image, float scale, const Transform &toWorld,
                               std::vector<Portal> portals)
    : image_(std::move(image)), scale_(scale), toWorld_(toWorld), toLocal_(toWorld.inverse()) {
    if (portals.size() > size_t(kMaxPortals))
        throw std::invalid_argument("at most " + std::to_string(kMaxPortals) + " portals");
    // The sampling grid has half-texel cells (2W x 2H). Each lies inside one patch of the
    // bilinear lookup (the square between four texel centres), whose average over the cell
    // is its value at the cell centre; that value is positive wherever the lookup is, so
    // no lit direction has pdf 0, and the distribution follows the lookup closely.
    // (Measured: a one-cell-per-texel grid, weights filtered to the lookup's cell averages,
    // is 15% faster on an HDRI-lit sphere but nearly doubles its RMSE at equal spp; the
    // sun's bilinear peak varies within a texel.)
    gw_ = 2 * image_->width();
    gh_ = 2 * image_->height();
    rowSin_.resize(size_t(gh_));
    for (int y = 0; y < gh_; ++y) rowSin_[size_t(y)] = std::sin(kPi * (y + 0.5f) / gh_);
    std::vector<float> weights(size_t(gw_) * gh_);
    double sum = 0;
    for (int y = 0; y < gh_; ++y)
        for (int x = 0; x < gw_; ++x) sum += weights[size_t(y) * gw_ + x] = cellWeight(x, y);
    int w = image_->width(), h = image_->height();
    for (int y = 0; y < h; ++y) {
        float sinTheta = std::sin(kPi * (y + 0.5f) / h);
        for (int x = 0; x < w; ++x) {
            float l = image_->at(x, y).luminance();
            if (std::isfinite(l) && l > 0) totalLuminance_ += double(l) * sinTheta * (2 * M_PI / w) * (M_PI / h);
        }
    }
    dist_ = Distribution2D(weights, gw_, gh_);
    cellPdfScale_ = sum > 0 ? float(double(gw_) * gh_ / sum) : 0;
    // Portal tables at the resolution of the sampling grid (two cells per texel): coarser
    // tables spread a small sun over too wide a cell (measured: 3.4x the variance of
    // direct sunlight at 512 cells, for a 1k map, than at 1024).
    int n = std::clamp(2 * h, 64, 1024);
    for (const Portal &p : portals)
        for (bool flip : {false, true})
            portalSides_.emplace_back(p.corner, p.ex, p.ey, flip, [&](const Vec3f &d) { return Le(d).luminance(); }, n);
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
    int x0 = int(fx);  // u in [0, 1) puts fx in [-1, w - 1]: wrap without a division
    if (x0 < 0 || x0 >= w) x0 = ((x0 % w) + w) % w;
    int x1 = x0 + 1 == w ? 0 : x0 + 1;
    int y0 = std::clamp(int(fy), 0, h - 1), y1 = std::clamp(int(fy) + 1, 0, h - 1);
    Color3 c = (image_->at(x0, y0) * (1 - tx) + image_->at(x1, y0) * tx) * (1 - ty) +
               (image_->at(x0, y1) * (1 - tx) + image_->at(x1, y1) * tx) * ty;
    return c * scale_;
}

float EnvironmentMap::cellWeight(int cx, int cy) const {
    float l = lookup(Vec2f((cx + 0.5f) / gw_, (cy + 0.5f) / gh_)).luminance();
    return std::isfinite(l) && l > 0 ? l * rowSin_[size_t(cy)] : 0;
}

float EnvironmentMap::cellPdf(Vec2f uv) const {
    int cx = std::min(gw_ - 1, int(uv.x * float(gw_))), cy = std::min(gh_ - 1, int(uv.y * float(gh_)));
    return cellWeight(cx, cy) * cellPdfScale_;
}

Color3 EnvironmentMap::Le(const Vec3f &dir) const {
    Vec3f d = toLocal_.vector(dir);
    float l = length(d);
    if (!(l > 0)) return Color3(0);
    return lookup(directionToUV(d / l));
}

bool EnvironmentMap::sampleMap(Vec2f u, LightSample &s) const {
    Vec2f uv = dist_.sample(u, nullptr);
    float pdfUV = cellPdf(uv);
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

float EnvironmentMap::pdfMap(const Vec3f &wi) const {
    Vec3f d = toLocal_.vector(wi);
    float l = length(d);
    if (!(l > 0)) return 0;
    d = d / l;
    float sinTheta = safeSqrt(1 - d.y * d.y);
    if (!(sinTheta > 1e-6f)) return 0;
    return cellPdf(directionToUV(d)) / (2 * kPi * kPi * sinTheta);
}

double EnvironmentMap::portalWindows(const Vec3f &ref, PortalDistribution::Window *w) const {
    double total = 0;
    for (size_t i = 0; i < portalSides_.size(); ++i) {
        if (!portalSides_[i].window(ref, w[i])) w[i].mass = 0;
        total += w[i].mass;
    }
    return total;
}

float EnvironmentMap::mixturePdf(const Vec3f &wi, const PortalDistribution::Window *w, double total) const {
    // Side i is chosen with probability mass_i / total and samples with pdf_i.
    double portal = 0;
    for (size_t i = 0; i < portalSides_.size(); ++i)
        if (w[i].mass > 0) portal += w[i].mass / total * portalSides_[i].pdf(w[i], wi);
    return float(kMapFraction * pdfMap(wi) + (1 - kMapFraction) * portal);
}

bool EnvironmentMap::sample(const Vec3f &ref, Vec2f u, float uc, LightSample &s) const {
    if (portalSides_.empty()) return sampleMap(u, s);
    PortalDistribution::Window w[2 * kMaxPortals];
    double total = portalWindows(ref, w);
    if (!(total > 0)) return sampleMap(u, s);
    if (uc < kMapFraction) {
        if (!sampleMap(u, s)) return false;
    } else {
        double pick = double(uc - kMapFraction) / (1 - kMapFraction) * total;
        size_t i = 0, last = 0;  // the side whose interval holds pick (one with mass > 0)
        for (size_t j = 0; j < portalSides_.size(); ++j)
            if (w[j].mass > 0) last = j;
        while (i < last && !(pick < w[i].mass && w[i].mass > 0)) pick -= w[i++].mass;
        if (!portalSides_[i].sample(w[i], u, s.wi)) return false;
        s.L = Le(s.wi);
        s.dist = INFINITY;
        s.delta = false;
    }
    s.pdf = mixturePdf(s.wi, w, total);
    return s.pdf > 0;
}

float EnvironmentMap::pdf(const Vec3f &ref, const Vec3f &wi, const SurfaceHit *) const {
    if (portalSides_.empty()) return pdfMap(wi);
    PortalDistribution::Window w[2 * kMaxPortals];
    double total = portalWindows(ref, w);
    if (!(total > 0)) return pdfMap(wi);
    return mixturePdf(wi, w, total);
}

float EnvironmentMap::power() const { return float(totalLuminance_) * scale_ * kPi * radius_ * radius_; }

Image EnvironmentMap::pdfImage() const {
    int w = image_->width(), h = image_->height();  // one value per texel (at its centre)
    Image out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Vec2f uv((x + 0.5f) / w, (y + 0.5f) / h);
            float sinTheta = std::sin(kPi * uv.y);
            out.at(x, y) = Color3(cellPdf(uv) / (2 * kPi * kPi * sinTheta));
        }
    return out;
}

}  // namespace musa
