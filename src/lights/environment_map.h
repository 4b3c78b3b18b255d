// An environment map: radiance from every direction, read from a lat-long image.
//
// Convention (Mitsuba 3's envmap): for a direction d in the map's frame,
// u = atan2(d.x, -d.z) / (2 pi) wrapped to [0,1), v = acos(d.y) / pi, with image row 0
// at the zenith (+y) and the image centre (u = 0.5) facing +z... see docs/scene-format.md.
// Lookups are bilinear on texel centres. Importance sampling follows a continuous 2D
// distribution whose density (w.r.t. du dv) is the bilinear interpolation of luminance x
// sin(theta) between the texel centres, the lookup's own interpolation, so every direction
// the lookup lights has a non-zero pdf and a small sun is drawn in proportion to its
// radiance within each texel. (A cell lighter than float resolution of its band's
// cdf, under 6e-8 of the band, is never drawn, though its pdf is not 0; with MIS the BSDF
// samples still find it.)
//
// Where the caller allows an incomplete pdf (LightContext::allowIncompletePdf: MIS with a
// BSDF or phase sample), sampling follows a second distribution built the same way from
// the luminance above the map's mean (MIS compensation, Karlik et al. 2019, as pbrt-v4's
// image infinite light): directions dimmer than the mean get pdf 0 and are left to the
// BSDF sample, so light samples go to the sun and the bright sky. It is built on first use.
//
// Portals (pbrt-v4's name) are rectangles, such as windows, through which the map lights
// an interior. They change only sampling, never the light: from a point, most samples
// follow the map's distribution restricted to what the point sees through the portals
// (lights/portal.h), the rest the whole map's, and the pdf is that mixture's. So the
// image is the same with or without portals, and openings that are not portals still
// let light in.
#pragma once
#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>
#include "core/distribution.h"
#include "core/half_image.h"
#include "core/image.h"
#include "core/transform.h"
#include "lights/light.h"
#include "lights/portal.h"

namespace musa {

class EnvironmentMap final : public Light {
public:
    /// A world-space rectangle corner + s ex + t ey, s and t in [0, 1].
    struct Portal {
        Vec3f corner, ex, ey;
    };
    static constexpr int kMaxPortals = 16;
    /// Share of the samples drawn from the whole map's distribution when portals are set.
    static constexpr float kMapFraction = 0.2f;

    EnvironmentMap(std::shared_ptr<const Image> image, float scale, const Transform &toWorld,
                   std::vector<Portal> portals = {});

    bool sample(const LightContext &at, Vec2f u, float uc, LightSample &s) const override;
    float pdf(const LightContext &at, const Vec3f &wi, const SurfaceHit *onLight) const override;
    float power() const override;
    bool isInfinite() const override { return true; }
    Color3 Le(const Vec3f &dir) const override;
    /// One direction-to-texel mapping and one texel fetch for both.
    Color3 LeAndPdf(const Vec3f &dir, const LightContext &from, float *pdfOut) const override;
    void preprocess(const Vec3f &, float radius) override { radius_ = radius; }

    /// Map-frame direction <-> (u, v).
    static Vec2f directionToUV(const Vec3f &d);
    static Vec3f uvToDirection(Vec2f uv);

    /// The solid-angle density of each texel's centre direction, as an image: of the
    /// compensated distribution if `incomplete` (see above).
    Image pdfImage(bool incomplete = false) const;
    /// Whether the texels are held in half precision (HalfImage: when that is exact).
    bool halfTexels() const { return !half_.empty(); }

private:
    /// One of the two sampling distributions: over (u - half a texel, v), vertices at texel
    /// centres, whose values are (luminance - offset) x sin(theta), at least 0.
    struct Sampling {
        BilinearDistribution2D dist;
        float offset = 0;
    };
    BilinearDistribution2D buildDistribution(float offset) const;
    /// The full distribution, or (if `incomplete`) the compensated one.
    const Sampling &sampling(bool incomplete) const;
    /// A bilinear lookup at uv: its four texels (x0, y0), (x1, y0), (x0, y1), (x1, y1),
    /// read once for both the radiance and the density, their weights, and the row of
    /// the sampling grid it falls in (grid rows 1..h are the texel rows; 0 and h + 1 the
    /// poles). Its texels are also the vertices of the grid cell it falls in.
    struct Footprint {
        int x0, x1, y0, y1, row;
        float tx, ty;
        Color3 t[4];
    };
    /// The footprint of uv; its texels are copied from `known` when it reads the same.
    Footprint footprint(Vec2f uv, const Footprint *known = nullptr) const;
    /// The grid cell between grid rows j, j + 1 and columns i, i + 1, as a footprint.
    Footprint cellFootprint(int row, int x0) const;
    void fetchTexels(Footprint &f) const;
    /// Prefetches the texels of the sampling grid's cells `column` .. `column` + count - 1
    /// in the band between grid rows `row` and `row` + 1. (Inlined: GCC would take an
    /// out-of-line call for one without side effects, and drop it.)
    [[gnu::always_inline]] inline void prefetchCells(int row, int column, int count) const;
    Color3 texel(int x, int y) const { return half_.empty() ? image_->at(x, y) : half_.at(x, y); }
    const void *texelAddress(int x, int y) const {
        return half_.empty() ? static_cast<const void *>(&image_->at(x, y)) : half_.address(x, y);
    }
    /// The two texel rows whose centres bound grid row `row` and the one below it (a pole's
    /// band repeats the first or last row).
    void texelRows(int row, int &y0, int &y1) const {
        y0 = std::clamp(row - 1, 0, height_ - 1);
        y1 = std::min(row, height_ - 1);
    }
    Color3 lookup(const Footprint &f) const;
    /// A vertex of the sampling grid: a texel's luminance less `offset`, at least 0, x
    /// sin(theta) of the grid row.
    float vertexValue(const Color3 &texel, int row, float offset) const;
    /// The vertex values of the footprint's grid cell (in BilinearDistribution2D::place's
    /// order), from its texels.
    void cellValues(const Footprint &f, float offset, float v[4]) const;
    /// The sampling density of s at uv (whose footprint is f), w.r.t. du dv.
    float uvPdf(Vec2f uv, const Footprint &f, const Sampling &s) const;
    /// The solid-angle density of the map's distribution s at a unit map-frame direction.
    float mapPdf(const Vec3f &local, Vec2f uv, const Footprint &f, const Sampling &s) const;
    /// Direction from the map's distribution sm: world direction, radiance, solid-angle pdf.
    bool sampleMap(Vec2f u, const Sampling &sm, LightSample &s) const;
    float pdfMap(const Vec3f &wi, const Sampling &s) const;
    /// What ref sees through each portal side (mass 0 where nothing); the total mass.
    double portalWindows(const Vec3f &ref, PortalDistribution::Window *w) const;
    /// The pdf of the mixture, given the map's own density of wi.
    float mixturePdf(const Vec3f &wi, float mapPdf, const PortalDistribution::Window *w, double total) const;
    /// The density with which sample(ref) draws wi, given the map's own density of wi:
    /// the portal mixture's where ref sees the map through a portal.
    float withPortals(const Vec3f &ref, const Vec3f &wi, float mapPdf) const;
    HalfImage half_;                     // the texels, when half precision holds them exactly
    std::shared_ptr<const Image> image_;  // otherwise
    int width_, height_;
    float scale_;
    Transform toWorld_, toLocal_;
    Sampling full_;
    mutable std::unique_ptr<Sampling> compensated_;  // built by the first sampling(true)
    mutable std::once_flag compensatedOnce_;
    mutable std::atomic<const Sampling *> compensatedReady_{nullptr};  // compensated_, or full_ if none
    float halfTexel_ = 0;
    std::vector<float> rowY_, rowSin_;  // v and sin(theta) of each grid row
    float radius_ = 1;
    std::vector<PortalDistribution> portalSides_;  // two per portal: seen from either side
};

}  // namespace musa
