// Every warp and sampler against its density: chi-square on the sphere, and the
// density integrating to one.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>
#include <gtest/gtest.h>
#include "core/distribution.h"
#include "core/warp.h"
#include "samplers/sampler.h"
#include "tests/stats.h"

using namespace musa;

namespace {
void expectChi2(const std::function<std::optional<Vec3f>(PCG32 &)> &s, const std::function<double(const Vec3f &)> &pdf,
                double integral = 1) {
    auto r = test::chi2Directions(s, pdf, 500000);
    EXPECT_TRUE(r.passed) << r.message;
    EXPECT_NEAR(r.integral, integral, 2e-3) << r.message;
}
}  // namespace

TEST(Warp, UniformSphere) {
    expectChi2([](PCG32 &r) { return warp::squareToUniformSphere(r.next2D()); },
               [](const Vec3f &v) { return warp::squareToUniformSpherePdf(v); });
}

TEST(Warp, UniformHemisphere) {
    expectChi2([](PCG32 &r) { return warp::squareToUniformHemisphere(r.next2D()); },
               [](const Vec3f &v) { return warp::squareToUniformHemispherePdf(v); });
}

TEST(Warp, CosineHemisphere) {
    expectChi2([](PCG32 &r) { return warp::squareToCosineHemisphere(r.next2D()); },
               [](const Vec3f &v) { return warp::squareToCosineHemispherePdf(v); });
}

TEST(Warp, UniformCone) {
    float cosMax = 0.8f;  // on a cell boundary, so the integral is exact
    expectChi2([&](PCG32 &r) { return warp::squareToUniformCone(r.next2D(), cosMax); },
               [&](const Vec3f &v) { return warp::squareToUniformConePdf(v, cosMax); });
}

TEST(Warp, CosinePowerLobe) {
    for (float n : {0.0f, 1.0f, 10.0f}) {
        expectChi2([&](PCG32 &r) { return warp::squareToCosinePowerHemisphere(r.next2D(), n); },
                   [&](const Vec3f &v) { return warp::squareToCosinePowerHemispherePdf(v, n); });
    }
}

TEST(Warp, UniformBallDirectionAndRadius) {
    // Directions are uniform on the sphere, and the radius has density 3 r^2.
    expectChi2([](PCG32 &r) { Vec2f u = r.next2D(); return warp::cubeToUniformBall(u, r.nextFloat()); },
               [](const Vec3f &) { return double(kInv4Pi); });
    PCG32 rng(5, 6);
    int inner = 0, n = 200000;
    for (int i = 0; i < n; ++i) {
        Vec2f u = rng.next2D();
        if (length(warp::cubeToUniformBall(u, rng.nextFloat())) < 0.5f) ++inner;
    }
    double p = 0.125, sigma = std::sqrt(p * (1 - p) / n);
    EXPECT_NEAR(double(inner) / n, p, 5 * sigma);
}

TEST(Warp, DiskIsUniform) {
    PCG32 rng(1, 2);
    const int res = 10, n = 200000;
    std::vector<int> bins(res * res, 0);
    int inside = 0;
    for (int i = 0; i < n; ++i) {
        Vec2f p = warp::squareToUniformDisk(rng.next2D());
        ASSERT_LE(p.x * p.x + p.y * p.y, 1.0001f);
        // Equal-area rings x sectors.
        float r2 = p.x * p.x + p.y * p.y;
        float phi = std::atan2(p.y, p.x) + kPi;
        int ri = std::min(res - 1, int(r2 * res)), pi = std::min(res - 1, int(phi / (2 * kPi) * res));
        ++bins[ri * res + pi];
        ++inside;
    }
    double e = double(inside) / (res * res), chi2 = 0;
    for (int b : bins) chi2 += (b - e) * (b - e) / e;
    EXPECT_GT(test::chi2PValue(chi2, res * res - 1), 0.001) << chi2;
}

TEST(Warp, TriangleIsUniform) {
    PCG32 rng(9, 1);
    int n = 200000, lower = 0;
    for (int i = 0; i < n; ++i) {
        Vec2f b = warp::squareToUniformTriangle(rng.next2D());
        ASSERT_GE(b.x, 0);
        ASSERT_GE(b.y, 0);
        ASSERT_LE(b.x + b.y, 1.0001f);
        if (b.x + b.y < std::sqrt(0.5f)) ++lower;  // inner similar triangle has half the area
    }
    EXPECT_NEAR(double(lower) / n, 0.5, 5 * std::sqrt(0.25 / n));
}

// The bilinear warp: its points follow its pdf (chi-square on a 16 x 16 grid, the cells'
// expected counts the pdf's exact integrals), the pdf integrates to 1, the map is
// monotonic in each uniform, and equal weights leave the square uniform.
TEST(Warp, BilinearFollowsItsPdf) {
    const float cases[3][4] = {{0.2f, 1, 0.05f, 0.6f}, {1, 1, 0.01f, 0.01f}, {0.01f, 0.3f, 0.9f, 0.01f}};
    for (const auto &w : cases) {
        const int g = 16, n = 200000;
        std::vector<double> observed(g * g, 0), expected(g * g, 0);
        PCG32 rng(3, 5);
        for (int i = 0; i < n; ++i) {
            Vec2f p = warp::squareToBilinear(rng.next2D(), w);
            ASSERT_TRUE(p.x >= 0 && p.x <= 1 && p.y >= 0 && p.y <= 1);
            observed[size_t(std::min(int(p.y * g), g - 1) * g + std::min(int(p.x * g), g - 1))] += 1;
        }
        double integral = 0;
        for (int y = 0; y < g; ++y)
            for (int x = 0; x < g; ++x) {
                // (a bilinear function's mean over a cell is its value at the centre)
                double c = warp::squareToBilinearPdf({(x + 0.5f) / g, (y + 0.5f) / g}, w) / (g * g);
                expected[size_t(y * g + x)] = c * n;
                integral += c;
            }
        EXPECT_NEAR(integral, 1, 1e-5);
        test::Chi2Result r = test::chi2FromCounts(observed, expected, n, 0.01, 5);
        EXPECT_TRUE(r.passed) << r.message;
        for (float t = 0.05f; t < 1; t += 0.1f) {
            EXPECT_LE(warp::squareToBilinear({t, 0.5f}, w).x, warp::squareToBilinear({t + 0.05f, 0.5f}, w).x);
            EXPECT_LE(warp::squareToBilinear({0.5f, t}, w).y, warp::squareToBilinear({0.5f, t + 0.05f}, w).y);
        }
    }
    const float flat[4] = {0.4f, 0.4f, 0.4f, 0.4f};
    Vec2f p = warp::squareToBilinear({0.3f, 0.8f}, flat);
    EXPECT_NEAR(p.x, 0.3f, 1e-6f);
    EXPECT_NEAR(p.y, 0.8f, 1e-6f);
    EXPECT_NEAR(warp::squareToBilinearPdf(p, flat), 1, 1e-6f);
}

// Samplers: every 2D dimension is uniform, and CMJ is stratified in 2D and 1D.
TEST(Sampler, CMJIsStratified) {
    CMJSampler s(64, 7);
    for (int dim = 0; dim < 4; ++dim) {
        std::vector<int> cells(64, 0), rows(64, 0), cols(64, 0);
        for (int i = 0; i < 64; ++i) {
            s.startPixelSample(3, 5, i);
            for (int d = 0; d < dim; ++d) s.next2D();
            Vec2f u = s.next2D();
            ASSERT_GE(u.x, 0);
            ASSERT_LT(u.x, 1);
            ++cells[int(u.x * 8) + 8 * int(u.y * 8)];
            ++cols[int(u.x * 64)];
            ++rows[int(u.y * 64)];
        }
        for (int c : cells) EXPECT_EQ(c, 1);
        for (int c : cols) EXPECT_EQ(c, 1);
        for (int c : rows) EXPECT_EQ(c, 1);
    }
    std::vector<int> strata(64, 0);
    for (int i = 0; i < 64; ++i) {
        s.startPixelSample(3, 5, i);
        ++strata[int(s.next1D() * 64)];
    }
    for (int c : strata) EXPECT_EQ(c, 1);
}

TEST(Sampler, SobolDimensionOneMatchesItsDirectionNumbersAtEveryIndexBit) {
    // The tabulated dimension 1 against its definition: xor of the direction numbers
    // v_0 = 2^31, v_k = v_(k-1) ^ (v_(k-1) >> 1) for the index's set bits.
    PCG32 rng(5, 5);
    for (int k = 0; k < 2000; ++k) {
        uint32_t i = k < 32 ? 1u << k : rng.nextUInt();
        uint32_t r = 0, v = 1u << 31;
        for (uint32_t b = i; b; b >>= 1, v ^= v >> 1)
            if (b & 1) r ^= v;
        ASSERT_EQ(sobol::dim1(i), r) << "index " << i;
    }
}

TEST(Sampler, SobolDrawsFollowTheirDefinitionInEveryDimension) {
    // The sampler's shortcuts (the reversed index kept per sample, the dimension hash's
    // table for the first dimensions, dimension 1 tabulated reversed) against the
    // definition: index shuffled by an Owen scramble, then dimensions 0 and 1 of it
    // scrambled, with seeds from hashing (pixel, dimension). Past the table too.
    auto unit = [](uint32_t bits) { return std::min(float(bits >> 8) * 0x1p-24f, 0x1.fffffep-1f); };
    const uint64_t seed = 77;
    SobolSampler s(64, seed);
    for (int index : {0, 1, 37, 63}) {
        const int x = 5, y = 9;
        s.startPixelSample(x, y, index);
        const uint64_t pixelHash = hashCombine(seed ^ 0x50b01u, (uint64_t(y) << 32) | uint64_t(x));
        for (uint32_t dim = 0; dim < 600; ++dim) {
            uint64_t d = hashCombine(pixelHash, dim);
            uint32_t i = sobol::owenScramble(uint32_t(index), uint32_t(d));
            float x0 = unit(sobol::owenScramble(sobol::dim0(i), uint32_t(d >> 32)));
            if (dim % 3 == 2) {
                ASSERT_EQ(s.next1D(), x0) << "index " << index << " dimension " << dim;
                continue;
            }
            Vec2f u = s.next2D();
            ASSERT_EQ(u.x, x0) << "index " << index << " dimension " << dim;
            ASSERT_EQ(u.y, unit(sobol::owenScramble(sobol::dim1(i), uint32_t(mixBits(d))))) << "dimension " << dim;
        }
    }
}

TEST(Sampler, SobolIsANetInEveryDimension) {
    // The raw sequence first: Sobol' dimensions 0 and 1 of 2^m points are a (0,m,2)-net.
    for (int m : {4, 5, 6}) {
        int n = 1 << m;
        for (int a = 0; a <= m; ++a) {  // elementary intervals 2^-a wide, 2^-(m-a) tall
            std::vector<int> cells(size_t(n), 0);
            for (int i = 0; i < n; ++i) {
                uint32_t x = sobol::dim0(uint32_t(i)), y = sobol::dim1(uint32_t(i));
                size_t cx = a ? size_t(x >> (32 - a)) : 0, cy = a < m ? size_t(y >> (32 - (m - a))) : 0;
                ++cells[cx + (size_t(1) << a) * cy];
            }
            for (int c : cells) ASSERT_EQ(c, 1) << "m " << m << " a " << a;
        }
    }
    // Scrambled and shuffled, per pixel and dimension: still nets, for 2^m spp (m odd and
    // even), in every 2D dimension; 1D dimensions have one point per stratum.
    for (int m : {4, 5, 6}) {
        int n = 1 << m;
        SobolSampler s(n, 11);
        for (int px : {0, 17}) {
            for (int dim = 0; dim < 5; ++dim) {
                for (int a = 0; a <= m; ++a) {
                    std::vector<int> cells(size_t(n), 0);
                    for (int i = 0; i < n; ++i) {
                        s.startPixelSample(px, 3, i);
                        for (int d = 0; d < dim; ++d) s.next2D();
                        Vec2f u = s.next2D();
                        ASSERT_GE(u.x, 0);
                        ASSERT_LT(u.y, 1);
                        size_t cx = size_t(u.x * float(1 << a)), cy = size_t(u.y * float(1 << (m - a)));
                        ++cells[cx + (size_t(1) << a) * cy];
                    }
                    for (int c : cells) ASSERT_EQ(c, 1) << "m " << m << " pixel " << px << " dim " << dim << " a " << a;
                }
                std::vector<int> strata(size_t(n), 0);
                for (int i = 0; i < n; ++i) {
                    s.startPixelSample(px, 3, i);
                    for (int d = 0; d < dim; ++d) s.next1D();
                    ++strata[size_t(s.next1D() * float(n))];
                }
                for (int c : strata) ASSERT_EQ(c, 1) << "1D dim " << dim;
            }
        }
    }
}

namespace {
// Whether the points are a (0,m,2)-net, n = 2^m: one point in every elementary interval
// of area 1/n (2^-a wide and 2^-(m-a) tall, for every a).
bool isNet(const std::vector<Vec2f> &pts, std::string &why) {
    int m = 0;
    while ((size_t(1) << m) < pts.size()) ++m;
    if ((size_t(1) << m) != pts.size()) return why = "not 2^m points", false;
    for (int a = 0; a <= m; ++a) {
        std::vector<int> cells(pts.size(), 0);
        for (Vec2f u : pts) {
            if (!(u.x >= 0 && u.x < 1 && u.y >= 0 && u.y < 1)) return why = "outside [0,1)^2", false;
            ++cells[size_t(u.x * float(1 << a)) + (size_t(1) << a) * size_t(u.y * float(1 << (m - a)))];
        }
        for (int c : cells)
            if (c != 1) return why = "intervals 2^-" + std::to_string(a) + " wide hold " + std::to_string(c), false;
    }
    return true;
}
}  // namespace

TEST(Sampler, ZSobolPixelsAndAlignedGroupsOfPixelsAreNets) {
    // Each pixel's 2^m samples are a (0,m,2)-net in every 2D dimension (m odd and even), and
    // so are the samples of an aligned 2x2 or 4x4 group of pixels together, a coarser net:
    // this is what spreads the error as blue noise. Also across the edge of a 256x256
    // block, and one point per stratum in 1D.
    for (int m : {0, 1, 2, 3, 4}) {
        ZSobolSampler s(1 << m, 9);
        for (int group : {1, 2, 4}) {
            for (auto [x0, y0] : {std::pair{0, 0}, std::pair{12, 4}, std::pair{252, 508}}) {
                for (int dim = 0; dim < 5; ++dim) {
                    std::vector<Vec2f> pts;
                    std::vector<float> line;
                    for (int y = y0; y < y0 + group; ++y)
                        for (int x = x0; x < x0 + group; ++x)
                            for (int i = 0; i < (1 << m); ++i) {
                                s.startPixelSample(x, y, i);
                                for (int d = 0; d < dim; ++d) s.next2D();
                                pts.push_back(s.next2D());
                                s.startPixelSample(x, y, i);
                                for (int d = 0; d < dim; ++d) s.next1D();
                                line.push_back(s.next1D());
                            }
                    std::string why;
                    EXPECT_TRUE(isNet(pts, why)) << "m " << m << " group " << group << " at " << x0 << "," << y0
                                                 << " dim " << dim << ": " << why;
                    std::vector<int> strata(line.size(), 0);
                    for (float u : line) ++strata[size_t(u * float(line.size()))];
                    for (int c : strata) ASSERT_EQ(c, 1) << "1D, m " << m << " group " << group << " dim " << dim;
                }
            }
        }
    }
}

TEST(Sampler, ZSobolBlocksAndDimensionsAreDecorrelated) {
    // The same pixel in the next 256x256 block, and the next dimension, get other numbers;
    // over many pixels, dimension 0 and dimension 1 are uncorrelated.
    ZSobolSampler s(16, 4);
    s.startPixelSample(3, 7, 2);
    Vec2f a = s.next2D();
    s.startPixelSample(3 + 256, 7, 2);
    Vec2f b = s.next2D();
    EXPECT_NE(a.x, b.x);
    double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
    int n = 0;
    for (int px = 0; px < 64; ++px)
        for (int py = 0; py < 8; ++py)
            for (int i = 0; i < 16; ++i) {
                s.startPixelSample(px, py, i);
                double u = s.next2D().x, v = s.next2D().x;
                sx += u, sy += v, sxy += u * v, sxx += u * u, syy += v * v, ++n;
            }
    double cov = sxy / n - sx / n * sy / n, r = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    EXPECT_LT(std::abs(r), 4 / std::sqrt(double(n))) << r;
    // The pattern is set by spp rounded up to a power of two.
    EXPECT_TRUE(s.samePatternAt(9));
    EXPECT_FALSE(s.samePatternAt(32));
}

TEST(Sampler, SobolDimensionsAndPixelsAreDecorrelated) {
    // Padding: the x of dimension 0 and of dimension 1 of the same samples are
    // uncorrelated (no repeated pattern); two pixels' points differ.
    SobolSampler s(64, 2);
    double sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
    int n = 0;
    for (int px = 0; px < 200; ++px)
        for (int i = 0; i < 64; ++i) {
            s.startPixelSample(px, 1, i);
            double a = s.next2D().x, b = s.next2D().x;
            sx += a, sy += b, sxy += a * b, sxx += a * a, syy += b * b, ++n;
        }
    double cov = sxy / n - sx / n * sy / n, r = cov / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    EXPECT_LT(std::abs(r), 4 / std::sqrt(double(n))) << r;
    s.startPixelSample(0, 0, 5);
    Vec2f p0 = s.next2D();
    s.startPixelSample(1, 0, 5);
    Vec2f p1 = s.next2D();
    EXPECT_NE(p0.x, p1.x);
}

namespace {
constexpr int kSamplerKinds = 4;
/// Sampler `kind`: 0 independent, 1 cmj, 2 sobol, 3 zsobol.
std::unique_ptr<Sampler> makeSampler(int kind, int spp, uint64_t seed) {
    if (kind == 0) return std::make_unique<IndependentSampler>(spp, seed);
    if (kind == 1) return std::make_unique<CMJSampler>(spp, seed);
    if (kind == 2) return std::make_unique<SobolSampler>(spp, seed);
    return std::make_unique<ZSobolSampler>(spp, seed);
}
}  // namespace

TEST(Sampler, EverySamplerIsUniform) {
    for (int kind = 0; kind < kSamplerKinds; ++kind) {
        std::unique_ptr<Sampler> s = makeSampler(kind, 16, 1);
        const int res = 8;
        std::vector<int> bins(res * res, 0);
        int n = 0;
        for (int px = 0; px < 2000; ++px)
            for (int i = 0; i < 16; ++i) {
                s->startPixelSample(px, 0, i);
                s->next2D();
                Vec2f u = s->next2D();
                ++bins[int(u.x * res) + res * int(u.y * res)];
                ++n;
            }
        double e = double(n) / (res * res), chi2 = 0;
        for (int b : bins) chi2 += (b - e) * (b - e) / e;
        EXPECT_GT(test::chi2PValue(chi2, res * res - 1), 0.001) << s->name() << " chi2 " << chi2;
    }
}

TEST(Sampler, SameInputsSameNumbers) {
    // A sampler's numbers depend on (pixel, index, seed, spp) alone: nothing from the pixels,
    // indices, seeds or spp it saw before leaks in (sobol and zsobol keep per-pixel state).
    auto draw = [](Sampler &s, int x, int y, int index) {
        s.startPixelSample(x, y, index);
        std::vector<float> v;
        for (int d = 0; d < 40; ++d) {  // past the 64 dimensions sobol and zsobol keep
            Vec2f p = s.next2D();
            v.insert(v.end(), {p.x, p.y, s.next1D()});
        }
        return v;
    };
    for (int kind = 0; kind < kSamplerKinds; ++kind) {
        auto used = makeSampler(kind, 16, 3);
        const std::string name = used->name();
        // Every draw of `used` against a new sampler with the same settings.
        auto check = [&](int x, int y, int index, const char *what) {
            auto fresh = makeSampler(kind, used->samplesPerPixel(), used->seed());
            EXPECT_EQ(draw(*used, x, y, index), draw(*fresh, x, y, index)) << name << ": " << what;
        };
        check(1, 2, 5, "first pixel");
        check(9, 2, 1, "another pixel in the row");
        check(9, 9, 1, "another pixel in the column");
        check(1, 2, 5, "back to the first");
        check(1, 2, 4, "another sample of the pixel");
        const std::vector<float> seed3 = draw(*used, 1, 2, 5);
        used->setSeed(7);
        check(1, 2, 5, "another seed");
        EXPECT_NE(draw(*used, 1, 2, 5), seed3) << name << ": the seed changes the numbers";
        used->setSeed(3);
        check(1, 2, 5, "the seed set back");
        used->setSamplesPerPixel(64);
        check(1, 2, 5, "64 spp");
        used->setSamplesPerPixel(16);
        check(1, 2, 5, "spp set back");
    }
}

namespace {
// Chi-square of BilinearDistribution2D samples against the exact integral of its bilinear
// density over each grid cell's quarters (so the shape within a cell is tested, not only
// the cells' masses), with bins expected to get fewer than 5 samples pooled.
void checkBilinear2D(const std::vector<float> &f, int nx, const std::vector<float> &rowY, int samples) {
    BilinearDistribution2D d(f, nx, rowY);
    const size_t cols = size_t(nx) - 1, rows = rowY.size() - 1;
    auto corner = [&](size_t j, size_t i) { return double(f[j * size_t(nx) + i]); };
    auto binOf = [&](Vec2f p, size_t &j, size_t &i) {  // cell (j, i) and quarter 0..3
        j = size_t(std::upper_bound(rowY.begin(), rowY.end(), p.y) - rowY.begin()) - 1;
        double x = p.x * double(cols);
        i = std::min(size_t(x), cols - 1);
        double ty = (p.y - rowY[j]) / (rowY[j + 1] - rowY[j]);
        return (x - double(i) >= 0.5 ? 1 : 0) + (ty >= 0.5 ? 2 : 0);
    };
    std::vector<double> counts(rows * cols * 4, 0);
    PCG32 rng(3, 7);
    int failed = 0;
    for (int s = 0; s < samples; ++s) {
        Vec2f p;
        float pdf;
        // A draw may fail where it rounds onto a vertex or edge of density 0, e.g. when the
        // uniform number equals a cdf value exactly.
        if (!d.sample(rng.next2D(), p, pdf)) {
            ++failed;
            continue;
        }
        ASSERT_TRUE(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1);
        size_t j, i;
        int q = binOf(p, j, i);
        ASSERT_GT(corner(j, i) + corner(j, i + 1) + corner(j + 1, i) + corner(j + 1, i + 1), 0)
            << "a cell with zero density was sampled";
        ASSERT_NEAR(pdf, d.pdf(p), 1e-4f * pdf) << "sampled pdf and pdf() disagree in cell " << j << "," << i;
        counts[(j * cols + i) * 4 + size_t(q)] += 1;
    }
    // Expected share of each quarter: the bilinear density's exact integral over it.
    auto lin = [](double a, double b, double t0, double t1) {  // integral of lerp(a, b, t) over [t0, t1]
        return a * (t1 - t0) + (b - a) * (t1 * t1 - t0 * t0) / 2;
    };
    double total = 0, integral = 0;
    std::vector<double> mass(counts.size());
    for (size_t j = 0; j < rows; ++j)
        for (size_t i = 0; i < cols; ++i)
            for (int q = 0; q < 4; ++q) {
                double s0 = (q & 1) * 0.5, t0 = (q >> 1) * 0.5, area = (rowY[j + 1] - rowY[j]) / double(cols);
                // Integrate over x at the quarter's two row fractions' ends: bilinear = lerp in t of
                // the rows' x-integrals.
                double bottom = lin(corner(j, i), corner(j, i + 1), s0, s0 + 0.5);
                double top = lin(corner(j + 1, i), corner(j + 1, i + 1), s0, s0 + 0.5);
                double m = lin(bottom, top, t0, t0 + 0.5) * area;
                mass[(j * cols + i) * 4 + size_t(q)] = m;
                total += m;
                // The density's average over a quarter is its value at the quarter's centre.
                Vec2f c(float((double(i) + s0 + 0.25) / double(cols)),
                        float(rowY[j] + (t0 + 0.25) * (rowY[j + 1] - rowY[j])));
                integral += d.pdf(c) * area / 4;
            }
    EXPECT_LT(failed, samples / 10000) << "draws that found density 0";
    samples -= failed;
    EXPECT_NEAR(d.integral(), total, 1e-5 * total);
    EXPECT_NEAR(integral, 1, 1e-4);
    double chi2 = 0, pooledObs = 0, pooledExp = 0;
    int dof = -1;
    for (size_t b = 0; b < counts.size(); ++b) {
        double expected = samples * mass[b] / total;
        if (expected < 5) {
            pooledObs += counts[b];
            pooledExp += expected;
            continue;
        }
        chi2 += (counts[b] - expected) * (counts[b] - expected) / expected;
        ++dof;
    }
    if (pooledExp > 0) {
        chi2 += (pooledObs - pooledExp) * (pooledObs - pooledExp) / pooledExp;
        ++dof;
    }
    EXPECT_GT(test::chi2PValue(chi2, dof), 1e-3) << "chi2 " << chi2 << " dof " << dof;
}
}  // namespace

TEST(Distribution, BilinearFollowsItsInterpolatedValuesAtAnyWidth) {
    // Widths below one cache line of cdf values, between, and above 256 (several lines at
    // the top level of the row search); rows unevenly spaced, a black first and last row
    // (as the environment map's poles), a black row inside, zero vertices, and a sun.
    for (auto [nx, ny] : {std::pair{5, 4}, std::pair{37, 7}, std::pair{300, 5}}) {
        std::vector<float> f(size_t(nx) * size_t(ny));
        PCG32 rng(11, uint64_t(nx));
        for (float &v : f) v = rng.nextFloat() < 0.2f ? 0 : rng.nextFloat();
        for (int x = 0; x < nx; ++x) {
            f[size_t(x)] = 0;
            f[size_t(ny - 1) * size_t(nx) + size_t(x)] = 0;
            f[size_t(2) * size_t(nx) + size_t(x)] = 0;  // row 2 is black
        }
        f[size_t(ny - 2) * size_t(nx) + size_t(nx / 2)] = 50;  // a sun on one vertex
        std::vector<float> rowY(static_cast<size_t>(ny));
        for (int y = 1; y < ny; ++y) rowY[size_t(y)] = rowY[size_t(y) - 1] + 0.5f + rng.nextFloat();
        for (float &y : rowY) y /= rowY.back();
        rowY.back() = 1;
        SCOPED_TRACE(std::to_string(nx) + "x" + std::to_string(ny));
        checkBilinear2D(f, nx, rowY, 200000);
    }
}

TEST(Distribution, BilinearOfZeroValuesDrawsNothing) {
    BilinearDistribution2D d(std::vector<float>(6, 0), 3, {0, 1});
    Vec2f p;
    float pdf;
    EXPECT_FALSE(d.sample({0.3f, 0.6f}, p, pdf));
    EXPECT_EQ(d.pdf({0.3f, 0.6f}), 0);
}

// A distribution that keeps no copy of its values, given them cell by cell by its owner,
// draws exactly the points and densities of one that keeps them.
TEST(Distribution, BilinearWithValuesSuppliedByTheOwner) {
    const int nx = 41;  // more than one block of kFan cells
    std::vector<float> rowY = {0, 0.1f, 0.45f, 0.5f, 1}, values(rowY.size() * nx);
    PCG32 rng(4, 2);
    for (float &v : values) v = rng.nextFloat() < 0.2f ? 0 : rng.nextFloat() * 3;
    BilinearDistribution2D kept(values, nx, rowY), bare(values, nx, rowY, false);
    int drawn = 0;
    for (int k = 0; k < 20000; ++k) {
        Vec2f u = rng.next2D(), p, q;
        float pdf = 0, pdfBare = 0;
        bool a = kept.sample(u, p, pdf);
        BilinearDistribution2D::Cell c;
        // The block it reports before its last read holds the cell it finds.
        int blocks = 0;
        size_t first = 0, band = 0;
        ASSERT_TRUE(bare.locate(u, c, [&](size_t b, size_t column) {
            ++blocks;
            band = b;
            first = column;
        }));
        ASSERT_EQ(blocks, 1);
        EXPECT_EQ(band, c.j);
        EXPECT_TRUE(first <= c.i && c.i < first + BilinearDistribution2D::kFan) << first << " " << c.i;
        BilinearDistribution2D::Cell plain;
        ASSERT_TRUE(bare.locate(u, plain));
        EXPECT_TRUE(plain.j == c.j && plain.i == c.i && plain.ux == c.ux && plain.uy == c.uy);
        const float *r0 = &values[c.j * nx + c.i], *r1 = r0 + nx;
        float v[4] = {r0[0], r0[1], r1[0], r1[1]};
        bool b = bare.place(c, v, q, pdfBare);
        ASSERT_EQ(a, b);
        if (!a) continue;
        ++drawn;
        EXPECT_EQ(p.x, q.x);
        EXPECT_EQ(p.y, q.y);
        EXPECT_EQ(pdf, pdfBare);
    }
    EXPECT_GT(drawn, 19000);
}

// The guide table only narrows the search: every draw is the i with cdf(i) <= u <
// cdf(i + 1), for sizes around and above the table's (2^16), runs of zero weights, a
// single huge weight, u on the table's steps and on the cdf's own values.
TEST(Distribution, OneDimensionalGuideTableFindsTheInverse) {
    PCG32 rng(8, 3);
    for (size_t n : {size_t(1), size_t(2), size_t(3), size_t(7), size_t(64), size_t(1000), size_t(65537), size_t(300000)}) {
        std::vector<float> w(n);
        for (size_t i = 0; i < n; ++i) w[i] = rng.nextFloat() < 0.3f ? 0 : rng.nextFloat();
        if (n > 10) {
            for (size_t i = n / 3; i < n / 2; ++i) w[i] = 0;  // a long run of zeros
            w[n / 5] = 1e6f;                                  // one entry holding most of the mass
        }
        Distribution1D d(w);
        std::vector<float> us;
        for (int k = 0; k < 20000; ++k) us.push_back(rng.nextFloat());
        for (int k = 0; k <= 256; ++k) us.push_back(std::min(k / 256.0f, 0x1.fffffep-1f));
        for (size_t i = 0; i < n; i += std::max<size_t>(1, n / 500)) us.push_back(std::min(float(d.cdf(i)), 0x1.fffffep-1f));
        us.push_back(0x1.fffffep-1f);
        for (float u : us) {
            size_t i = d.sampleDiscrete(u);
            ASSERT_LT(i, n);
            ASSERT_LE(d.cdf(i), double(u)) << "n " << n << ", u " << u;
            ASSERT_GT(d.cdf(i + 1), double(u)) << "n " << n << ", u " << u;
            // The pmf and the remapped uniform (which a single entry returns without a search).
            float pmf, ur;
            ASSERT_EQ(d.sampleDiscrete(u, &pmf, &ur), i);
            ASSERT_EQ(pmf, d.pmf(i));
            ASSERT_NEAR(ur, (double(u) - d.cdf(i)) / (d.cdf(i + 1) - d.cdf(i)), 1e-6) << "n " << n << ", u " << u;
            ASSERT_LT(ur, 1.0f);
        }
    }
    Distribution1D none(std::vector<float>{});
    float pmf = 1;
    EXPECT_EQ(none.sampleDiscrete(0.5f, &pmf), 0u);
    EXPECT_EQ(pmf, 0);
}

TEST(Distribution, OneDimensionalSkipsZeroWeights) {
    Distribution1D d({0, 1, 0, 0, 3, 0});
    std::vector<int> counts(6, 0);
    for (int k = 0; k < 4000; ++k) {
        float pmf;
        size_t i = d.sampleDiscrete((k + 0.5f) / 4000, &pmf);
        ASSERT_LT(i, 6u);
        ++counts[i];
        EXPECT_FLOAT_EQ(pmf, d.pmf(i));
    }
    EXPECT_EQ(counts[0] + counts[2] + counts[3] + counts[5], 0);
    EXPECT_EQ(counts[1], 1000);
    EXPECT_EQ(counts[4], 3000);
    EXPECT_EQ(d.sampleDiscrete(0.0f), 1u);
    EXPECT_EQ(d.sampleDiscrete(0x1.fffffep-1f), 4u);
}

// PiecewiseLinear1D against the exact integral of its linear interpolation over each
// segment's quarters; its density integrates to 1 and agrees with the draws' densities.
TEST(Distribution, PiecewiseLinear1DFollowsItsInterpolatedValues) {
    for (int n : {2, 3, 9, 257}) {
        SCOPED_TRACE(n);
        std::vector<float> f(static_cast<size_t>(n));
        PCG32 rng(5, uint64_t(n));
        for (float &v : f) v = rng.nextFloat() < 0.25f ? 0 : rng.nextFloat();
        f[0] = 0;
        if (n > 3) f[size_t(n / 2)] = 20;  // a peak on one point
        if (n == 2) f[1] = 1;              // a ramp
        PiecewiseLinear1D d(f);
        const size_t segs = size_t(n) - 1, bins = segs * 4;
        std::vector<double> observed(bins, 0), expected(bins, 0);
        double total = 0;
        for (size_t i = 0; i < segs; ++i)
            for (int q = 0; q < 4; ++q) {
                double t0 = q * 0.25, t1 = t0 + 0.25, a = f[i], b = f[i + 1];
                double m = (a * (t1 - t0) + (b - a) * (t1 * t1 - t0 * t0) / 2) / double(segs);
                expected[i * 4 + size_t(q)] = m;
                total += m;
            }
        EXPECT_NEAR(d.integral(), total, 1e-6 * total);
        const int samples = 200000;
        int failed = 0;
        for (int s = 0; s < samples; ++s) {
            float x, pdf;
            if (!d.sample(rng.nextFloat(), x, pdf)) {
                ++failed;
                continue;
            }
            ASSERT_TRUE(x >= 0 && x < 1) << x;
            ASSERT_NEAR(pdf, d.pdf(x), 1e-5f * pdf);
            observed[std::min(size_t(x * float(bins)), bins - 1)] += 1;
        }
        EXPECT_LT(failed, samples / 10000) << "draws that found density 0";
        for (double &e : expected) e *= double(samples - failed) / total;
        test::Chi2Result r = test::chi2FromCounts(observed, expected, samples - failed, 0.01, 4);
        EXPECT_TRUE(r.passed) << r.message;
        double integral = 0;  // midpoint rule on a grid finer than the segments
        for (int k = 0; k < 100000; ++k) integral += d.pdf((float(k) + 0.5f) / 100000) / 100000;
        EXPECT_NEAR(integral, 1, 1e-4);
        // Monotonic in u, so stratified uniforms stay stratified.
        float prev = -1;
        for (int k = 0; k < 1000; ++k) {
            float x, pdf;
            if (!d.sample((float(k) + 0.5f) / 1000, x, pdf)) continue;
            EXPECT_GE(x, prev);
            prev = x;
        }
    }
    float x, pdf;
    EXPECT_FALSE(PiecewiseLinear1D(std::vector<float>(4, 0)).sample(0.5f, x, pdf));
}
