#include "media/medium.h"

namespace musa {

bool Medium::clipToGrid(const Vec3f &o, const Vec3f &d, float tMax, Vec3f &og, Vec3f &dg, float &t0, float &t1) const {
    og = worldToGrid_.point(o);
    dg = worldToGrid_.vector(d);
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(og[a]) || !std::isfinite(dg[a])) return false;  // (a degenerate box)
    t0 = 0;
    t1 = tMax;
    for (int a = 0; a < 3; ++a) {
        if (dg[a] == 0) {
            if (!(og[a] >= 0 && og[a] <= 1)) return false;
            continue;
        }
        float tn = -og[a] / dg[a], tf = (1 - og[a]) / dg[a];
        if (tn > tf) std::swap(tn, tf);
        t0 = std::max(t0, tn);
        t1 = std::min(t1, tf);
    }
    return t0 < t1;
}

MediumSample Medium::sampleGrid(const Ray &ray, float tMax, uint64_t seed) const {
    MediumSample m;
    Vec3f og, dg;
    float t0, t1;
    if (!clipToGrid(ray.o, ray.d, tMax, og, dg, t0, t1)) return m;
    PCG32 rng(seed, mixBits(seed));
    const float stMax = sigmaT_.maxComponent();
    Color3 w(1);
    grid_->forEachBlock(og, dg, t0, t1, [&](float ta, float tb, float dmax) {
        const float smaj = dmax * stMax;  // a bound on every channel's sigma_t in this block
        if (!(smaj > 0)) return true;
        for (float t = ta;;) {
            t = std::max(t - std::log1p(-rng.nextFloat()) / smaj, std::nextafter(t, INFINITY));  // (always moves)
            if (!(t < tb)) return true;
            float density = grid_->lookup(og + dg * t);
            Color3 st = sigmaT_ * density;
            float real = st.average();
            if (rng.nextFloat() * smaj < real) {  // a real collision: scatter, weighted by the albedo
                m.scattered = true;
                m.t = t;
                w *= sigmaS_ * density / real;
                return false;
            }
            Color3 null(std::max(0.0f, smaj - st.r), std::max(0.0f, smaj - st.g), std::max(0.0f, smaj - st.b));
            w *= null / null.average();
        }
    });
    m.weight = w;
    return m;
}

Color3 Medium::transmittanceGrid(const Vec3f &o, const Vec3f &d, float dist, uint64_t seed) const {
    Vec3f og, dg;
    float t0, t1;
    if (!clipToGrid(o, d, dist, og, dg, t0, t1)) return Color3(1);
    PCG32 rng(seed, mixBits(seed));
    const float stMax = sigmaT_.maxComponent();
    Color3 tr(1);
    grid_->forEachBlock(og, dg, t0, t1, [&](float ta, float tb, float dmax) {
        const float smaj = dmax * stMax;
        if (!(smaj > 0)) return true;
        for (float t = ta;;) {
            t = std::max(t - std::log1p(-rng.nextFloat()) / smaj, std::nextafter(t, INFINITY));  // (always moves)
            if (!(t < tb)) return true;
            Color3 st = sigmaT_ * grid_->lookup(og + dg * t);
            tr *= Color3(std::max(0.0f, 1 - st.r / smaj), std::max(0.0f, 1 - st.g / smaj), std::max(0.0f, 1 - st.b / smaj));
            if (tr.maxComponent() < 0.05f) {  // Russian roulette on a small estimate (unbiased)
                if (rng.nextFloat() < 0.75f) {
                    tr = Color3(0);
                    return false;
                }
                tr *= 4.0f;
            }
        }
    });
    return tr;
}

}  // namespace musa
