#include "lights/environment_map.h"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include "core/latlong.h"
#include "core/trig.h"
#include "lights/factories.h"
#include "params/load_context.h"

namespace musa {

EnvironmentMap::EnvironmentMap(std::shared_ptr<const Image> image, float scale, const Transform &toWorld,
                               std::vector<Portal> portals)
    : half_(HalfImage::exactCopy(*image)), image_(std::move(image)), width_(image_->width()), height_(image_->height()),
      scale_(scale), toWorld_(toWorld), toLocal_(toWorld.inverse()) {
    if (portals.size() > size_t(kMaxPortals))
        throw std::invalid_argument("at most " + std::to_string(kMaxPortals) + " portals");
    // The sampling density is the bilinear interpolation, on a grid whose vertices are
    // the texel centres, of luminance x sin(theta): the lookup's own interpolation of the
    // luminance, so a small sun is drawn in proportion to its radiance across each texel,
    // and no direction the lookup lights has pdf 0. Columns wrap around (the last repeats
    // the first); above the first row of centres and below the last, the lookup is
    // constant in v, and extra rows at the poles (where sin(theta) = 0) close the grid.
    // (Measured on the env-map benchmark, a sphere under chinese_garden_1k.hdr, at equal
    // spp: a piecewise-constant density on half-texel cells has 34% more variance, and one
    // on quarter-texel cells 10% more, with 8 times the memory of this grid.)
    // Lookups and sampling read texels at random, so their cost is mostly cache misses:
    // half-precision texels (when exact) halve the memory they miss in.
    if (!half_.empty()) image_.reset();
    int w = width_, h = height_;
    rowSin_.resize(size_t(h) + 2);
    rowY_.resize(size_t(h) + 2);
    for (int j = 0; j < h + 2; ++j) {
        rowY_[size_t(j)] = j == 0 ? 0.0f : j == h + 1 ? 1.0f : (j - 0.5f) / h;
        rowSin_[size_t(j)] = j == 0 || j == h + 1 ? 0.0f : std::sin(kPi * rowY_[size_t(j)]);
    }
    full_.offset = 0;
    full_.dist = buildDistribution(0);
    halfTexel_ = 0.5f / float(w);
    // Portal tables with two cells per texel row: coarser
    // tables spread a small sun over too wide a cell (measured: 3.4x the variance of
    // direct sunlight at 512 cells, for a 1k map, than at 1024).
    int n = std::clamp(2 * h, 64, 1024);
    for (const Portal &p : portals)
        for (bool flip : {false, true})
            portalSides_.emplace_back(p.corner, p.ex, p.ey, flip, [&](const Vec3f &d) { return Le(d).luminance(); }, n);
}

BilinearDistribution2D EnvironmentMap::buildDistribution(float offset) const {
    // The grid's values are read back from the texels when sampling (cellValues), so the
    // distribution keeps no copy: the lines the draw reads are then the ones the radiance
    // lookup of the drawn direction reads next.
    int w = width_, h = height_;
    std::vector<float> values((size_t(h) + 2) * (size_t(w) + 1));
    for (int j = 0; j < h + 2; ++j) {
        int y = std::clamp(j - 1, 0, h - 1);
        for (int i = 0; i <= w; ++i)
            values[size_t(j) * (size_t(w) + 1) + size_t(i)] = vertexValue(texel(i == w ? 0 : i, y), j, offset);
    }
    return BilinearDistribution2D(std::move(values), w + 1, rowY_, false);
}

const EnvironmentMap::Sampling &EnvironmentMap::sampling(bool incomplete) const {
    if (!incomplete) return full_;
    if (const Sampling *s = compensatedReady_.load(std::memory_order_acquire)) return *s;
    std::call_once(compensatedOnce_, [this] {
        // MIS compensation: the luminance above the map's mean (over solid angle, of the
        // lookup: pi/2 times the grid's integral of luminance x sin(theta) over du dv);
        // what is dimmer, BSDF sampling finds. A map with nothing above its mean (a
        // constant one) keeps the full distribution.
        auto s = std::make_unique<Sampling>();
        s->offset = float(0.5 * M_PI * full_.dist.integral());
        s->dist = buildDistribution(s->offset);
        if (s->dist.integral() > 0) compensated_ = std::move(s);
        compensatedReady_.store(compensated_ ? compensated_.get() : &full_, std::memory_order_release);
    });
    return *compensatedReady_.load(std::memory_order_acquire);
}

Vec2f EnvironmentMap::directionToUV(const Vec3f &d) {
    float u = atan2Poly(d.x, -d.z) * kInv2Pi;
    u -= std::floor(u);
    if (u >= 1) u = 0;
    float v = acosPoly(d.y) * kInvPi;
    return {u, v};
}

Vec3f EnvironmentMap::uvToDirection(Vec2f uv) { return latLongToDirection(uv); }

EnvironmentMap::Footprint EnvironmentMap::footprint(Vec2f uv, const Footprint *known) const {
    int w = width_, h = height_;
    float x = uv.x * w - 0.5f, y = uv.y * h - 0.5f;
    float fx = std::floor(x), fy = std::floor(y);
    int x0 = int(fx);  // u in [0, 1) puts fx in [-1, w - 1]: wrap without a division
    if (x0 < 0 || x0 >= w) x0 = ((x0 % w) + w) % w;
    int row = std::clamp(int(fy) + 1, 0, h);  // rows of the sampling grid: texel rows + 1
    Footprint f;
    if (known && known->x0 == x0 && known->row == row) {
        f = *known;
    } else {
        f = cellFootprint(row, x0);
    }
    f.tx = x - fx;
    f.ty = y - fy;
    return f;
}

EnvironmentMap::Footprint EnvironmentMap::cellFootprint(int row, int x0) const {
    Footprint f;
    f.x0 = x0;
    f.x1 = x0 + 1 == width_ ? 0 : x0 + 1;  // grid column w repeats column 0
    f.row = row;
    texelRows(row, f.y0, f.y1);
    f.tx = f.ty = 0;
    fetchTexels(f);
    return f;
}

void EnvironmentMap::fetchTexels(Footprint &f) const {
    f.t[0] = texel(f.x0, f.y0);
    f.t[1] = texel(f.x1, f.y0);
    f.t[2] = texel(f.x0, f.y1);
    f.t[3] = texel(f.x1, f.y1);
}

inline void EnvironmentMap::prefetchCells(int row, int column, int count) const {
    int last = std::min(column + count, width_ - 1);  // (the wrapped column is not prefetched)
    int y[2];
    texelRows(row, y[0], y[1]);
    for (int k = 0; k < 2; ++k) {
        auto a = uintptr_t(texelAddress(column, y[k])), b = uintptr_t(texelAddress(last, y[k]));
        for (uintptr_t line = a & ~uintptr_t(63); line <= b; line += 64)
            __builtin_prefetch(reinterpret_cast<const void *>(line));
    }
}

Color3 EnvironmentMap::lookup(const Footprint &f) const {
    Color3 c = (f.t[0] * (1 - f.tx) + f.t[1] * f.tx) * (1 - f.ty) + (f.t[2] * (1 - f.tx) + f.t[3] * f.tx) * f.ty;
    return c * scale_;
}

float EnvironmentMap::vertexValue(const Color3 &texel, int row, float offset) const {
    float l = texel.luminance() - offset;
    return std::isfinite(l) && l > 0 ? l * rowSin_[size_t(row)] : 0;
}

void EnvironmentMap::cellValues(const Footprint &f, float offset, float v[4]) const {
    v[0] = vertexValue(f.t[0], f.row, offset);
    v[1] = vertexValue(f.t[1], f.row, offset);
    v[2] = vertexValue(f.t[2], f.row + 1, offset);
    v[3] = vertexValue(f.t[3], f.row + 1, offset);
}

float EnvironmentMap::uvPdf(Vec2f uv, const Footprint &f, const Sampling &s) const {
    // The distribution's density, from the four texels the lookup reads (the grid cell's
    // vertices): an escaped ray's MIS weight costs no memory access beyond its radiance.
    float v[4];
    cellValues(f, s.offset, v);
    float x = uv.x - halfTexel_;
    return s.dist.densityAt(size_t(f.row), size_t(f.x0), v, {x < 0 ? x + 1 : x, uv.y});
}

float EnvironmentMap::mapPdf(const Vec3f &local, Vec2f uv, const Footprint &f, const Sampling &s) const {
    float sinTheta = safeSqrt(1 - local.y * local.y);
    if (!(sinTheta > 1e-6f)) return 0;
    return uvPdf(uv, f, s) / (2 * kPi * kPi * sinTheta);
}

Color3 EnvironmentMap::Le(const Vec3f &dir) const { return LeAndPdf(dir, Vec3f(0), nullptr); }

Color3 EnvironmentMap::LeAndPdf(const Vec3f &dir, const LightContext &from, float *pdfOut) const {
    Vec3f d = toLocal_.vector(dir);
    float l = length(d);
    if (pdfOut) *pdfOut = 0;
    if (!(l > 0)) return Color3(0);
    d = d / l;
    Vec2f uv = directionToUV(d);
    Footprint f = footprint(uv);
    Color3 c = lookup(f);
    if (pdfOut && !c.isBlack()) {
        const Sampling &s = sampling(from.allowIncompletePdf);
        *pdfOut = withPortals(from.p, normalize(dir), mapPdf(d, uv, f, s));
    }
    return c;
}

bool EnvironmentMap::sampleMap(Vec2f u, const Sampling &sm, LightSample &s) const {
    Vec2f uv;
    float pdfUV, v[4];
    BilinearDistribution2D::Cell cell;
    // The texels the cell's vertex values come from are fetched while the search reads
    // the cell's cdf: both are mostly cache misses, and the second waits on the first.
    auto prefetch = [this](size_t band, size_t column) {
        prefetchCells(int(band), int(column), int(BilinearDistribution2D::kFan));
    };
    if (!sm.dist.locate(u, cell, prefetch)) return false;
    Footprint fc = cellFootprint(int(cell.j), int(cell.i));
    cellValues(fc, sm.offset, v);
    if (!sm.dist.place(cell, v, uv, pdfUV)) return false;
    uv.x += halfTexel_;
    if (uv.x >= 1) uv.x -= 1;
    Vec3f dl = uvToDirection(uv);
    float sinTheta = safeSqrt(1 - dl.y * dl.y);
    if (!(sinTheta > 1e-6f)) return false;
    s.wi = normalize(toWorld_.vector(dl));
    s.pdf = pdfUV / (2 * kPi * kPi * sinTheta);
    s.L = lookup(footprint(uv, &fc));  // (the same texels, but where rounding moved uv)
    s.dist = INFINITY;
    s.delta = false;
    return true;
}

float EnvironmentMap::pdfMap(const Vec3f &wi, const Sampling &s) const {
    Vec3f d = toLocal_.vector(wi);
    float l = length(d);
    if (!(l > 0)) return 0;
    d = d / l;
    Vec2f uv = directionToUV(d);
    return mapPdf(d, uv, footprint(uv), s);
}

double EnvironmentMap::portalWindows(const Vec3f &ref, PortalDistribution::Window *w) const {
    double total = 0;
    for (size_t i = 0; i < portalSides_.size(); ++i) {
        if (!portalSides_[i].window(ref, w[i])) w[i].mass = 0;
        total += w[i].mass;
    }
    return total;
}

float EnvironmentMap::mixturePdf(const Vec3f &wi, float mapPdf, const PortalDistribution::Window *w,
                                 double total) const {
    // Side i is chosen with probability mass_i / total and samples with pdf_i.
    double portal = 0;
    for (size_t i = 0; i < portalSides_.size(); ++i)
        if (w[i].mass > 0) portal += w[i].mass / total * portalSides_[i].pdf(w[i], wi);
    return float(kMapFraction * mapPdf + (1 - kMapFraction) * portal);
}

bool EnvironmentMap::sample(const LightContext &at, Vec2f u, float uc, LightSample &s) const {
    const Vec3f &ref = at.p;
    const Sampling &sm = sampling(at.allowIncompletePdf);
    if (portalSides_.empty()) return sampleMap(u, sm, s);
    PortalDistribution::Window w[2 * kMaxPortals];
    double total = portalWindows(ref, w);
    if (!(total > 0)) return sampleMap(u, sm, s);
    if (uc < kMapFraction) {
        if (!sampleMap(u, sm, s)) return false;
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
    s.pdf = mixturePdf(s.wi, pdfMap(s.wi, sm), w, total);
    return s.pdf > 0;
}

float EnvironmentMap::withPortals(const Vec3f &ref, const Vec3f &wi, float mapPdf) const {
    if (portalSides_.empty()) return mapPdf;
    PortalDistribution::Window w[2 * kMaxPortals];
    double total = portalWindows(ref, w);
    return total > 0 ? mixturePdf(wi, mapPdf, w, total) : mapPdf;
}

float EnvironmentMap::pdf(const LightContext &at, const Vec3f &wi, const SurfaceHit *) const {
    return withPortals(at.p, wi, pdfMap(wi, sampling(at.allowIncompletePdf)));
}

float EnvironmentMap::power() const {
    // The integral of luminance over the sphere is the grid's (luminance x sin(theta) over
    // du dv) times the 2 pi^2 of d omega = 2 pi^2 sin(theta) du dv.
    return float(2 * M_PI * M_PI * full_.dist.integral()) * scale_ * kPi * radius_ * radius_;
}

Image EnvironmentMap::pdfImage(bool incomplete) const {
    const Sampling &s = sampling(incomplete);
    int w = width_, h = height_;  // one value per texel (at its centre)
    Image out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Vec2f uv((x + 0.5f) / w, (y + 0.5f) / h);
            float sinTheta = std::sin(kPi * uv.y);
            out.at(x, y) = Color3(uvPdf(uv, footprint(uv), s) / (2 * kPi * kPi * sinTheta));
        }
    return out;
}

namespace {
/// "portal": four corners of a rectangle in order, or "portals": a list of them.
std::vector<EnvironmentMap::Portal> loadPortals(const Props &p) {
    std::vector<EnvironmentMap::Portal> portals;
    auto one = [&](const json &v, const JsonPath &at) {
        const char *expected = "expected a portal: four corners of a rectangle in order, [[x, y, z], ...]";
        if (!v.is_array() || v.size() != 4) p.failAt(at, std::string(expected) + ", got " + describeJson(v));
        Vec3f c[4];
        for (size_t i = 0; i < 4; ++i) {
            JsonPath ai = at;
            ai.push_back(i);
            c[i] = p.toVec3(v[i], ai);
        }
        Vec3f ex = c[1] - c[0], ey = c[3] - c[0];
        float lx = length(ex), ly = length(ey);
        bool rect = lx > 0 && ly > 0 && std::isfinite(lx) && std::isfinite(ly) &&
                    std::abs(dot(ex, ey)) <= 1e-3f * lx * ly &&
                    length(c[0] + ex + ey - c[2]) <= 1e-3f * std::max(lx, ly);
        if (!rect) p.failAt(at, std::string(expected) + "; these corners do not make a rectangle");
        if (portals.size() == size_t(EnvironmentMap::kMaxPortals))
            p.failAt(at, "at most " + std::to_string(EnvironmentMap::kMaxPortals) + " portals");
        portals.push_back({c[0], ex, ey});
    };
    if (const json *v = p.find({"portal"})) one(*v, p.pathOf(p.keyOf({"portal"})));
    if (const json *v = p.find({"portals"})) {
        JsonPath at = p.pathOf(p.keyOf({"portals"}));
        if (!v->is_array()) p.failAt(at, "expected a list of portals, got " + describeJson(*v));
        for (size_t i = 0; i < v->size(); ++i) {
            JsonPath ai = at;
            ai.push_back(i);
            one((*v)[i], ai);
        }
    }
    return portals;
}
}  // namespace

/// An environment map object: {"type": "envmap", "filename", "scale", "transform" or
/// "mapping", "portals"}, and what darts' exporter adds from Blender's Environment
/// Texture node ("output": "color", "interpolation", "raw").
LightPtr createEnvironmentMap(const Props &p, LoadContext &ctx) {
    auto img = ctx.image(p, {"filename"}, p.getBool({"raw"}, false));
    float scale = p.getPositive({"scale"}, 1, true);
    Transform xf = p.getTransform({"transform"});
    if (p.has({"mapping"})) {
        Props m = p.child({"mapping"});
        xf = m.getTransform({"transform"}) * xf;
        m.ignore({"type"});
        m.checkUnused();
    }
    if (p.getString({"output"}, "color") != "color") p.fail("an environment map's output is its colour", {"output"});
    std::string filter = p.getString({"interpolation"}, "linear");
    if (filter != "linear") p.warn("an environment map is looked up bilinearly, not \"" + filter + "\"", {"interpolation"});
    return std::make_shared<EnvironmentMap>(img, scale, xf, loadPortals(p));
}

}  // namespace musa
