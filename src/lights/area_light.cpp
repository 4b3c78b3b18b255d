#include "lights/light.h"
#include "materials/material.h"
#include "shapes/shape.h"

namespace musa {

namespace {
class AreaLight final : public Light {
public:
    explicit AreaLight(const Shape *s) : shape_(s) {
        float L = 0;
        for (const Material *m : s->materials())
            if (m && m->isEmissive()) L = std::max(L, m->emittedAverage().luminance());
        power_ = L * s->sampledArea() * kPi;
    }

    bool sample(const LightContext &at, Vec2f u, float uc, LightSample &s) const override {
        SurfaceHit pt;
        float pdf = shape_->sampleToward(at, u, uc, pt);
        if (!(pdf > 0)) return false;
        Vec3f d = pt.p - at.p;
        float dist = length(d);
        if (!(dist > 0)) return false;
        s.wi = d / dist;
        s.dist = dist;
        s.p = pt.p;
        s.pdf = pdf;
        s.delta = false;
        const Material *m = shape_->material(pt.primId);
        pt.toViewer = -s.wi;
        s.L = m ? m->emitted(pt, pt.shading.toLocal(-s.wi)) : Color3(0);
        return true;
    }

    float pdf(const LightContext &at, const Vec3f &, const SurfaceHit *onLight) const override {
        return onLight ? shape_->pdfToward(at, *onLight) : 0;
    }

    float power() const override { return power_; }
    bool position(Vec3f &p) const override {
        Bounds3 b = shape_->bounds();
        if (!b.valid()) return false;
        p = (b.lo + b.hi) * 0.5f;
        return true;
    }
    bool bounds(LightBounds &lb) const override {
        lb.box = shape_->bounds();
        if (!lb.box.valid()) return false;
        lb.normals = shape_->normalCone();
        lb.twoSided = false;  // (the emitting materials' sides: front only unless two-sided)
        for (const Material *m : shape_->materials())
            if (m && m->isEmissive() && m->twoSided()) lb.twoSided = true;
        return true;
    }

private:
    const Shape *shape_;
    float power_;
};

}  // namespace

LightPtr makeAreaLight(const Shape *shape) { return std::make_shared<AreaLight>(shape); }

}  // namespace musa
