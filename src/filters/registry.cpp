#include "filters/registry.h"
#include <algorithm>
#include "filters/pixel_filter.h"

namespace musa {

namespace {

constexpr float kMaxFilterRadius = 32;  // pixels

/// A filter's `radius`, def when absent.
float filterRadius(const Props &p, float def) {
    float r = p.getPositive({"radius"}, def);
    if (r > kMaxFilterRadius)
        p.fail("expected a filter radius of at most " + std::to_string(int(kMaxFilterRadius)) + " pixels, got " +
                   describeJson(*p.find({"radius"})),
               {"radius"});
    return r;
}

using FilterPtr = std::shared_ptr<const PixelFilter>;

// Default radii follow the spelling a user brings: pbrt-v4's "triangle" is 2 pixels wide
// each side, Mitsuba 3's "tent" 1.
FilterPtr createBox(const Props &p, LoadContext &) { return std::make_shared<PixelFilter>(PixelFilter::box(filterRadius(p, 0.5f))); }
FilterPtr createTent(const Props &p, LoadContext &) { return std::make_shared<PixelFilter>(PixelFilter::tent(filterRadius(p, 1))); }
FilterPtr createTriangle(const Props &p, LoadContext &) {
    return std::make_shared<PixelFilter>(PixelFilter::tent(filterRadius(p, 2)));
}

// A gaussian's radius is 3 sigma (pbrt-v4: "sigma"), or 4 standard deviations when given
// as Mitsuba 3's "stddev".
FilterPtr createGaussian(const Props &p, LoadContext &) {
    bool stddev = p.has({"stddev"});
    float sigma = p.getPositive({"sigma", "stddev"}, 0.5f);
    if (sigma > kMaxFilterRadius) p.fail("expected a sigma of at most 32 pixels", {"sigma", "stddev"});
    PixelFilter f = PixelFilter::gaussian(sigma, filterRadius(p, std::min(kMaxFilterRadius, (stddev ? 4 : 3) * sigma)));
    if (!(f.pdf(Vec2f(0, 0)) > 0)) p.fail("the gaussian's radius is too small for its sigma", {"radius"});
    return std::make_shared<PixelFilter>(f);
}

// Filters with negative lobes: pbrt-v4's "mitchell" (radius 2, B = C = 1/3) and "sinc"
// (radius 4, tau 3); Mitsuba 3's "mitchell" (radius 2), "catmullrom" (B 0, C 1/2) and
// "lanczos" (3 lobes: radius and tau). A pixel's value is its samples' signed mean: the
// filter must be positive at its centre and in all.
FilterPtr checkedSigned(const Props &p, const PixelFilter &f) {
    double integral = 0;
    for (int k = 0; k < 4096; ++k) integral += f.evaluate(Vec2f(f.radius() * (float(k) + 0.5f) / 2048 - f.radius(), 0));
    if (!(f.evaluate(Vec2f(0, 0)) > 0) || !(integral > 0))
        p.failAt(p.pathOf("type"), "pixel filter \"" + f.describe() +
                                       "\" is not positive at its centre or does not integrate to a positive value");
    return std::make_shared<PixelFilter>(f);
}
FilterPtr createMitchell(const Props &p, LoadContext &) {
    float b = p.getFloat({"B"}, 1.0f / 3), c = p.getFloat({"C"}, 1.0f / 3);
    return checkedSigned(p, PixelFilter::mitchell(filterRadius(p, 2), b, c));
}
FilterPtr createCatmullRom(const Props &p, LoadContext &) {
    return checkedSigned(p, PixelFilter::mitchell(filterRadius(p, 2), 0, 0.5f));
}
FilterPtr createSinc(const Props &p, LoadContext &) {
    float tau = p.getPositive({"tau"}, 3);
    return checkedSigned(p, PixelFilter::lanczosSinc(filterRadius(p, 4), tau));
}
FilterPtr createLanczos(const Props &p, LoadContext &) {
    int lobes = p.getInt({"lobes"}, 3);
    if (lobes < 1 || float(lobes) > kMaxFilterRadius)
        p.fail("expected 1 to " + std::to_string(int(kMaxFilterRadius)) + " lobes, got " + std::to_string(lobes), {"lobes"});
    return checkedSigned(p, PixelFilter::lanczosSinc(float(lobes), float(lobes)));
}

}  // namespace

const Registry<const PixelFilter> &filterRegistry() {
    static const Registry<const PixelFilter> r = [] {
        Registry<const PixelFilter> reg("pixel filter");
        reg.add({"box"}, createBox);
        reg.add({"tent"}, createTent);
        reg.add({"triangle"}, createTriangle);
        reg.add({"gaussian"}, createGaussian);
        reg.add({"mitchell"}, createMitchell);
        reg.add({"catmullrom", "catmull_rom"}, createCatmullRom);
        reg.add({"lanczos"}, createLanczos);
        reg.add({"sinc", "lanczos_sinc"}, createSinc);
        return reg;
    }();
    return r;
}

PixelFilter readPixelFilter(const Props &c, LoadContext &ctx) {
    const std::string key = c.keyOf({"filter", "rfilter"});
    if (key.empty()) return PixelFilter();
    const json &v = *c.find({"filter", "rfilter"});
    if (v.is_string()) {
        // A name alone: that type with its defaults, errors placed at the key.
        if (!filterRegistry().contains(v.get<std::string>()))
            filterRegistry().failUnknown(c, c.pathOf(key), v.get<std::string>());
        json named = {{"type", v}};
        return *filterRegistry().create(Props(named, c.sourcePtr(), c.pathOf(key)), ctx);
    }
    if (!v.is_object())
        c.failAt(c.pathOf(key), "expected a pixel filter (a type name or an object with a \"type\"), got " + describeJson(v));
    return *filterRegistry().create(c.childAt(key), ctx);
}

}  // namespace musa
