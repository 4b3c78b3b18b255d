// An environment map: radiance from every direction, read from a lat-long image.
//
// Convention (Mitsuba 3's envmap): for a direction d in the map's frame,
// u = atan2(d.x, -d.z) / (2 pi) wrapped to [0,1), v = acos(d.y) / pi, with image row 0
// at the zenith (+y) and the image centre (u = 0.5) facing +z... see docs/scene-format.md.
// Lookups are bilinear on texel centres. Importance sampling follows a piecewise-
// constant 2D distribution of the bilinear luminance x sin(theta) on half-texel cells, so
// that every direction the lookup lights has a non-zero pdf. A cell's density is its
// weight over the grid's total, recomputed from the four texels the lookup of any
// direction in it reads: the pdf of an escaped ray costs no memory access beyond its
// radiance. (A cell lighter than float resolution of its row's cdf, under 6e-8 of the
// row, is never drawn, though its pdf is not 0; with MIS the BSDF samples still find it.)
//
// Portals (pbrt-v4's name) are rectangles, such as windows, through which the map lights
// an interior. They change only sampling, never the light: from a point, most samples
// follow the map's distribution restricted to what the point sees through the portals
// (lights/portal.h), the rest the whole map's, and the pdf is that mixture's. So the
// image is the same with or without portals, and openings that are not portals still
// let light in.
#pragma once
#include <vector>
#include "core/distribution.h"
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

    bool sample(const Vec3f &ref, Vec2f u, float uc, LightSample &s) const override;
    float pdf(const Vec3f &ref, const Vec3f &wi, const SurfaceHit *onLight) const override;
    float power() const override;
    bool isInfinite() const override { return true; }
    Color3 Le(const Vec3f &dir) const override;
    void preprocess(const Vec3f &, float radius) override { radius_ = radius; }

    /// Map-frame direction <-> (u, v).
    static Vec2f directionToUV(const Vec3f &d);
    static Vec3f uvToDirection(Vec2f uv);

    /// The solid-angle density of each texel's centre direction, as an image.
    Image pdfImage() const;
    /// World direction of a sample, for diagnostics.
    const Image &image() const { return *image_; }

private:
    Color3 lookup(Vec2f uv) const;
    /// A sampling cell's weight (luminance x sin(theta) at its centre) and the density
    /// (w.r.t. du dv) of the cell holding uv, from the texels the lookup reads.
    float cellWeight(int cx, int cy) const;
    float cellPdf(Vec2f uv) const;
    /// Direction from the map's distribution: world direction, radiance, solid-angle pdf.
    bool sampleMap(Vec2f u, LightSample &s) const;
    float pdfMap(const Vec3f &wi) const;
    /// What ref sees through each portal side (mass 0 where nothing); the total mass.
    double portalWindows(const Vec3f &ref, PortalDistribution::Window *w) const;
    float mixturePdf(const Vec3f &wi, const PortalDistribution::Window *w, double total) const;
    std::shared_ptr<const Image> image_;
    float scale_;
    Transform toWorld_, toLocal_;
    Distribution2D dist_;
    int gw_ = 0, gh_ = 0;        // sampling grid: two cells per texel on each axis
    std::vector<float> rowSin_;  // sin(theta) at each grid row's centre
    float cellPdfScale_ = 0;     // cells / sum of cell weights
    float radius_ = 1;
    double totalLuminance_ = 0;  // integral of luminance over the sphere (scale excluded)
    std::vector<PortalDistribution> portalSides_;  // two per portal: seen from either side
};

}  // namespace musa
