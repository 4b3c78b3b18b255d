#include "render/denoise.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include "render/parallel.h"

namespace musa {

namespace {

constexpr float kDemodEps = 1e-2f;  // albedo floor when dividing (black surfaces)
constexpr float kFar = 1e3f;        // per-pixel distance of a neighbour outside the image
constexpr int kBand = 32;           // rows per parallel work item
constexpr int kSureRadius = 4;      // box smoothing of the per-pixel error estimates

using Plane = std::vector<float>;

/// An image as three planes of floats (one per channel).
struct Planes {
    std::array<Plane, 3> c;
    Planes() = default;
    Planes(size_t n) {
        for (auto &p : c) p.assign(n, 0.f);
    }
    explicit Planes(const Image &img) : Planes(img.pixels().size()) {
        for (size_t i = 0; i < img.pixels().size(); ++i)
            for (int k = 0; k < 3; ++k) c[k][i] = img.pixels()[i][k];
    }
};

/// e^-x for x in [0, 30], to about 2e-6 relative: 2^(integer part) from the exponent
/// bits, 2^(fraction) from a degree-5 polynomial. Written so the compiler vectorises it.
inline float expNeg(float x) {
    float y = std::clamp(-x * 1.44269504f, -126.f, 0.f);
    float fi = std::floor(y), f = y - fi;
    float p = 1.f + f * (0.693147f + f * (0.240227f + f * (0.0555041f + f * (0.00961813f + f * 0.00133336f))));
    int32_t bits = (int32_t(fi) + 127) << 23;
    float scale;
    std::memcpy(&scale, &bits, sizeof scale);
    return p * scale;
}

/// Box mean of radius r over a w x h plane, clamped at the edges.
Plane boxMean(const Plane &in, int w, int h, int r) {
    Plane tmp(in.size()), out(in.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float s = 0;
            for (int t = -r; t <= r; ++t) s += in[size_t(y) * w + std::clamp(x + t, 0, w - 1)];
            tmp[size_t(y) * w + x] = s;
        }
    const float norm = 1.f / float((2 * r + 1) * (2 * r + 1));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float s = 0;
            for (int t = -r; t <= r; ++t) s += tmp[size_t(std::clamp(y + t, 0, h - 1)) * w + x];
            out[size_t(y) * w + x] = s * norm;
        }
    return out;
}

}  // namespace

Image denoise(const DenoiseInput &in, const DenoiseOptions &o) {
    const Image *all[] = {in.color, in.colorVar, in.albedo, in.albedoVar, in.normal, in.normalVar};
    for (const Image *img : all)
        if (!img || img->width() != in.color->width() || img->height() != in.color->height())
            throw std::invalid_argument("denoise: the colour, variance and feature images differ in size");
    const int w = in.color->width(), h = in.color->height();
    if (w == 0 || h == 0) return *in.color;
    const size_t np = size_t(w) * size_t(h);
    const int r = std::max(0, o.radius), f = std::max(0, o.patch);
    const float kc2 = o.kColor * o.kColor, kf2 = o.kFeature * o.kFeature;

    // Demodulated colour u = c / (albedo + eps), its variance, and the albedo factor.
    Planes u(*in.color), vu(*in.colorVar), mod(*in.albedo), n(*in.normal);
    for (int k = 0; k < 3; ++k)
        for (size_t i = 0; i < np; ++i) {
            float d = std::max(mod.c[k][i], 0.f) + kDemodEps;
            mod.c[k][i] = d;
            u.c[k][i] /= d;
            vu.c[k][i] /= d * d;
        }
    // The variance, averaged over a small box. (Measured on the denoise test's scene, as
    // the relative MSE's gain over raw at 1 / 2 / 4 / 16 spp, each the mean of 3 seeds,
    // features at kFeatureSpp: MIS 1.5x / 1.0x / 1.7x / 1.7x unaveraged, 6.0x / 3.3x /
    // 3.5x / 1.9x over 3x3, 4.4x / 4.6x / 3.8x / 1.9x over 5x5; NEE 4.2x / 2.0x / 8.0x /
    // 6.1x, 33x / 18x / 13x / 7.7x, 34x / 21x / 11x / 7.2x.)
    if (o.varianceRadius > 0)
        for (auto &plane : vu.c) plane = boxMean(plane, w, h, o.varianceRadius);
    // Feature variances and the per-pixel reciprocal of each feature distance's scale.
    Planes va(*in.albedoVar), vn(*in.normalVar), ia(np), in_(np);
    for (int k = 0; k < 3; ++k)
        for (size_t i = 0; i < np; ++i) {
            ia.c[k][i] = 1 / (3 * kf2 * std::max(o.tau, va.c[k][i]));
            in_.c[k][i] = 1 / (3 * kf2 * std::max(o.tau, vn.c[k][i]));
        }

    // Two candidates from one pass over the neighbours: with the features' weights (0) and
    // with the colour's alone (1); and each pixel's own share of its weights (for SURE).
    Planes out[2] = {Planes(np), Planes(np)};
    Plane self[2] = {Plane(np), Plane(np)};
    const size_t bands = size_t((h + kBand - 1) / kBand);
    struct None {};
    parallelFor<None>(
        bands, o.threads, [] { return std::make_shared<None>(); },
        [&](size_t band, None &) {
            const int y0 = int(band) * kBand, y1 = std::min(h, y0 + kBand);
            const int hy0 = std::max(0, y0 - f), hy1 = std::min(h, y1 + f);  // rows with a halo
            const int rows = hy1 - hy0, pw = w + 2 * f;
            const size_t bn = size_t(y1 - y0) * w;
            Plane dist(static_cast<size_t>(pw)), box(size_t(rows) * w), dc(w), wf(w), wc(w);
            Planes acc[2] = {Planes(bn), Planes(bn)};
            Plane wsum[2] = {Plane(bn, 0.f), Plane(bn, 0.f)};
            for (int dy = -r; dy <= r; ++dy)
                for (int dx = -r; dx <= r; ++dx) {
                    const int xa = std::max(0, -dx), xb = std::min(w, w - dx);
                    if (xa >= xb) continue;
                    // Colour distance of each halo row's pixels to their neighbours, then its
                    // horizontal patch sum (the row padded by f, edges repeated).
                    for (int y = hy0; y < hy1; ++y) {
                        float *d = dist.data() + f;
                        const int qy = y + dy;
                        if (qy < 0 || qy >= h) {
                            std::fill(dist.begin(), dist.end(), kFar);
                        } else {
                            std::fill(d, d + xa, kFar);
                            std::fill(d + xb, d + w, kFar);
                            // p = (x, y), q = (x + dx, qy); uq and vq point at q's row start
                            const size_t pr = size_t(y) * w, qRow = size_t(qy) * w;
                            for (int x = xa; x < xb; ++x) d[x] = 0;
                            for (int k = 0; k < 3; ++k) {
                                const float *up = u.c[k].data() + pr, *uq = u.c[k].data() + qRow;
                                const float *vp = vu.c[k].data() + pr, *vq = vu.c[k].data() + qRow;
                                for (int x = xa; x < xb; ++x) {
                                    float diff = up[x] - uq[x + dx];
                                    d[x] += (diff * diff - (vp[x] + std::min(vp[x], vq[x + dx]))) /
                                            (1e-10f + kc2 * (vp[x] + vq[x + dx]));
                                }
                            }
                            for (int x = xa; x < xb; ++x) d[x] = std::min(d[x] * (1.f / 3), kFar);
                            for (int t = 0; t < f; ++t) {
                                dist[size_t(t)] = d[0];
                                dist[size_t(f + w + t)] = d[w - 1];
                            }
                        }
                        float *b = box.data() + size_t(y - hy0) * w;
                        for (int x = 0; x < w; ++x) {
                            float s = 0;
                            for (int t = 0; t <= 2 * f; ++t) s += dist[size_t(x + t)];
                            b[x] = s;
                        }
                    }
                    const float norm = 1.f / float((2 * f + 1) * (2 * f + 1));
                    for (int y = y0; y < y1; ++y) {
                        const int qy = y + dy;
                        if (qy < 0 || qy >= h) continue;
                        std::fill(dc.begin(), dc.end(), 0.f);
                        for (int t = -f; t <= f; ++t) {
                            const float *b = box.data() + size_t(std::clamp(y + t, hy0, hy1 - 1) - hy0) * w;
                            for (int x = xa; x < xb; ++x) dc[x] += b[x];
                        }
                        // qr + x is q's index (unsigned arithmetic: dx may be negative, x + dx is not)
                        const size_t pr = size_t(y) * w, qr = size_t(qy) * w + size_t(dx), qRow = size_t(qy) * w;
                        for (int x = xa; x < xb; ++x) {
                            float sa = 0, sn = 0;  // channel means of the feature distances
                            for (int k = 0; k < 3; ++k) {
                                // (albedo + eps differences are albedo differences)
                                float ea = mod.c[k][pr + x] - mod.c[k][qr + x], en = n.c[k][pr + x] - n.c[k][qr + x];
                                float vpa = va.c[k][pr + x], vqa = va.c[k][qr + x];
                                float vpn = vn.c[k][pr + x], vqn = vn.c[k][qr + x];
                                float ta = (ea * ea - (vpa + std::min(vpa, vqa))) * ia.c[k][pr + x];
                                float tn = (en * en - (vpn + std::min(vpn, vqn))) * in_.c[k][pr + x];
                                sa += ta;
                                sn += tn;
                            }
                            float df = std::max(sa, sn);
                            float c = std::max(dc[x] * norm, 0.f);
                            wc[x] = expNeg(std::min(c, 30.f));
                            wf[x] = expNeg(std::min(std::max(c, df), 30.f));
                        }
                        const size_t j0 = size_t(y - y0) * w;
                        for (int k = 0; k < 3; ++k) {
                            const float *uq = u.c[k].data() + qRow;
                            float *a0 = acc[0].c[k].data() + j0, *a1 = acc[1].c[k].data() + j0;
                            for (int x = xa; x < xb; ++x) {
                                a0[x] += wf[x] * uq[x + dx];
                                a1[x] += wc[x] * uq[x + dx];
                            }
                        }
                        float *s0 = wsum[0].data() + j0, *s1 = wsum[1].data() + j0;
                        for (int x = xa; x < xb; ++x) {
                            s0[x] += wf[x];
                            s1[x] += wc[x];
                        }
                    }
                }
            for (int c = 0; c < 2; ++c)
                for (int y = y0; y < y1; ++y)
                    for (int x = 0; x < w; ++x) {
                        size_t j = size_t(y - y0) * w + x, p = size_t(y) * w + x;
                        float ws = wsum[c][j];  // >= 1: the pixel itself has weight 1
                        for (int k = 0; k < 3; ++k) out[c].c[k][p] = acc[c].c[k][j] / ws;
                        self[c][p] = 1 / ws;
                    }
        });

    // Per pixel, keep the candidate with the smaller estimated error. Stein's unbiased risk
    // estimate of a pixel's squared error is |F - c|^2 - var + 2 var dF/dc, with dF/dc
    // taken as the pixel's own share of its weights; it is noisy, so it is averaged over a
    // small box first (as Rousselle et al. do).
    Plane sure[2];
    for (int c = 0; c < 2; ++c) {
        Plane e(np, 0.f);
        for (int k = 0; k < 3; ++k)
            for (size_t i = 0; i < np; ++i) {
                float m2 = mod.c[k][i] * mod.c[k][i], d = out[c].c[k][i] - u.c[k][i], v = vu.c[k][i];
                e[i] += m2 * (d * d - v + 2 * v * self[c][i]);
            }
        sure[c] = boxMean(e, w, h, kSureRadius);
    }
    Image result(w, h);
    for (size_t i = 0; i < np; ++i) {
        int c = sure[1][i] < sure[0][i] ? 1 : 0;
        result.pixels()[i] = Color3(out[c].c[0][i] * mod.c[0][i], out[c].c[1][i] * mod.c[1][i], out[c].c[2][i] * mod.c[2][i]);
    }
    return result;
}

}  // namespace musa
