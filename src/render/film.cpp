#include "render/film.h"
#include <OpenEXR/ImfBoxAttribute.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfVecAttribute.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include "core/resources.h"

namespace musa {

Film::Film(int x0, int y0, int width, int height) : x0_(x0), y0_(y0), width_(width), height_(height) {
    if (width < 0 || height < 0) throw std::runtime_error("film has a negative size");
    size_t n = size_t(width) * size_t(height);
    // sums, squares and counts here, plus the mean image and encoded outputs when writing
    // (a product too large for 64 bits is as refused as a large one)
    constexpr uint64_t perPixel = 3 * sizeof(Color3) + sizeof(uint32_t) + 4;
    checkMemory(uint64_t(n) > UINT64_MAX / perPixel ? UINT64_MAX : uint64_t(n) * perPixel,
                "a " + std::to_string(width) + "x" + std::to_string(height) + " image");
    sum_.assign(n, Color3(0));
    sumSq_.assign(n, Color3(0));
    count_.assign(n, 0);
}

void Film::allowNegativeWeights() {
    if (!negative_.empty() || count_.empty()) return;
    checkMemory(uint64_t(count_.size()) * sizeof(NegativeSamples), "a " + std::to_string(width_) + "x" +
                                                                      std::to_string(height_) + " image's negative samples");
    negative_.assign(count_.size(), NegativeSamples());
}

void Film::add(const Film &o) {
    if (o.x0_ != x0_ || o.y0_ != y0_ || o.width_ != width_ || o.height_ != height_)
        throw std::runtime_error("films of different pixel windows cannot be added");
    if (o.allowsNegativeWeights()) allowNegativeWeights();
    for (size_t i = 0; i < count_.size(); ++i) add(i, o.pixel(i));
    hasVariance_ = hasVariance_ && o.hasVariance_;
}

uint32_t Film::minCount() const { return count_.empty() ? 0 : *std::min_element(count_.begin(), count_.end()); }
uint32_t Film::maxCount() const { return count_.empty() ? 0 : *std::max_element(count_.begin(), count_.end()); }

uint64_t Film::totalSamples() const {
    uint64_t t = 0;
    for (uint32_t c : count_) t += c;
    return t;
}

Color3 Film::mean(size_t i) const {
    uint32_t n = count_[i];
    if (n == 0) return Color3(0);
    NegativeSamples neg = negative(i);
    if (neg.count == 0) return sum_[i] / float(n);
    int64_t weight = int64_t(n) - 2 * int64_t(neg.count);
    if (weight != 0) return sum_[i] / float(weight);
    return (sum_[i] + neg.sum * 2) / float(n);
}

Color3 Film::meanVariance(size_t i) const {
    uint32_t n = count_[i];
    NegativeSamples neg = negative(i);
    if (neg.count == 0) return musa::varianceOfMean(sum_[i], sumSq_[i], n);
    if (n < 2) return Color3(0);
    Color3 all = sum_[i] + neg.sum * 2;  // of every sample's radiance, unsigned
    int64_t weight = int64_t(n) - 2 * int64_t(neg.count);
    if (weight == 0) return musa::varianceOfMean(all, sumSq_[i], n);  // of the mean that stands in
    // The delta method for the ratio of the signed sum to the signed count: the samples'
    // spread about the signed mean R, sum (L - R)^2 / (n - 1), over n, over the mean
    // weight squared.
    float fn = float(n), meanWeight = float(weight) / fn;
    Color3 r = sum_[i] / float(weight), m = all / fn;
    Color3 spread = (sumSq_[i] / fn - r * m * 2 + r * r) * (fn / (fn - 1));
    Color3 v = spread / (fn * meanWeight * meanWeight);
    return Color3(std::max(v.r, 0.f), std::max(v.g, 0.f), std::max(v.b, 0.f));
}

Image Film::image() const {
    Image img(width_, height_);
    for (size_t i = 0; i < count_.size(); ++i) img.pixels()[i] = mean(i);
    return img;
}

Image Film::varianceOfMean() const {
    Image var(width_, height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            size_t i = index(x, y);
            if (count_[i] != 1) {  // (of no sample: 0)
                var.pixels()[i] = meanVariance(i);
                continue;
            }
            // One sample cannot show its spread: half the squared difference from the
            // next pixel's mean in the row (the previous one's at the row's end), which is
            // the variance where the two see the same radiance. Noisy per pixel, as the
            // sample variance of two samples is; the denoiser averages it over 3x3. (The
            // mean squared, which stands in where nothing better is known, was about 25
            // times the real variance on the denoise test's MIS render at 1 spp: the filter
            // blurred that flat.)
            int qx = x + 1 < width_ ? x + 1 : x - 1;
            size_t q = qx >= 0 ? index(qx, y) : i;
            Color3 v = sum_[i] * sum_[i];  // (alone: nothing better is known)
            if (q != i && count_[q] > 0) {
                Color3 d = mean(i) - mean(q);
                v = d * d * 0.5f;
            }
            var.pixels()[i] = v;
        }
    return var;
}

namespace {

const char *const kSeed = "musaSeed", *const kTarget = "musaTargetSpp", *const kSpp = "musaSpp",
                  *const kScene = "musaSceneHash", *const kFull = "musaResolution", *const kRange = "musaSamples";
// The sums of the samples of weight -1 (beside their counts, "musa.negative").
const char *const kNegativeSums[] = {"musa.negsum.R", "musa.negsum.G", "musa.negsum.B"};

void writeExrAtomically(const std::string &path, const Film &film, const Image &mean, const RenderRecord &rec) {
    int w = film.width(), h = film.height();
    // A finished render needs only its image; an unfinished one, or a part of a render
    // (which a merge adds to others), keeps its exact sums and counts.
    bool complete = film.minCount() >= uint32_t(rec.rangeSpp()) && !rec.partial();
    Imath::Box2i display(Imath::V2i(0, 0), Imath::V2i(std::max(rec.fullWidth, 1) - 1, std::max(rec.fullHeight, 1) - 1));
    Imath::Box2i data(Imath::V2i(film.x0(), film.y0()), Imath::V2i(film.x0() + w - 1, film.y0() + h - 1));
    Imf::Header header(display, data);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.insert(kSeed, Imf::StringAttribute(std::to_string(rec.seed)));
    header.insert(kTarget, Imf::IntAttribute(rec.targetSpp));
    header.insert(kSpp, Imf::IntAttribute(int(film.minCount())));
    header.insert(kScene, Imf::StringAttribute(rec.sceneHash));
    header.insert(kFull, Imf::V2iAttribute(Imath::V2i(rec.fullWidth, rec.fullHeight)));
    header.insert(kRange, Imf::V2iAttribute(Imath::V2i(rec.sampleBegin, rec.end())));
    const char *rgb[] = {"R", "G", "B"}, *sums[] = {"musa.sum.R", "musa.sum.G", "musa.sum.B"},
               *squares[] = {"musa.sumsq.R", "musa.sumsq.G", "musa.sumsq.B"};
    for (const char *c : rgb) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    if (!complete) {
        for (const char *c : sums) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
        for (const char *c : squares) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
        header.channels().insert("musa.spp", Imf::Channel(Imf::UINT));
    }
    // The samples of weight -1, under a filter with negative lobes (written only then).
    bool signedSums = !complete && film.allowsNegativeWeights();
    if (signedSums) {
        header.channels().insert("musa.negative", Imf::Channel(Imf::UINT));
        for (const char *c : kNegativeSums) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    }
    Imf::FrameBuffer fb;
    ptrdiff_t origin = ptrdiff_t(film.x0()) + ptrdiff_t(film.y0()) * w;
    auto slice = [&](const void *base, Imf::PixelType t, size_t xs, size_t off) {
        const char *p = static_cast<const char *>(base) + off - origin * ptrdiff_t(xs);
        return Imf::Slice(t, const_cast<char *>(p), xs, xs * size_t(w));
    };
    for (int c = 0; c < 3; ++c) {
        fb.insert(rgb[c], slice(mean.pixels().data(), Imf::FLOAT, sizeof(Color3), size_t(c) * sizeof(float)));
        if (!complete) {
            fb.insert(sums[c], slice(&film.sum(0), Imf::FLOAT, sizeof(Color3), size_t(c) * sizeof(float)));
            fb.insert(squares[c], slice(&film.sumSq(0), Imf::FLOAT, sizeof(Color3), size_t(c) * sizeof(float)));
        }
    }
    std::vector<uint32_t> counts;
    std::vector<NegativeSamples> negatives;
    if (!complete) {
        counts.resize(film.pixelCount());
        for (size_t i = 0; i < counts.size(); ++i) counts[i] = film.count(i);
        fb.insert("musa.spp", slice(counts.data(), Imf::UINT, sizeof(uint32_t), 0));
    }
    if (signedSums) {
        negatives.resize(film.pixelCount());
        for (size_t i = 0; i < negatives.size(); ++i) negatives[i] = film.negative(i);
        const size_t xs = sizeof(NegativeSamples);
        fb.insert("musa.negative", slice(negatives.data(), Imf::UINT, xs, offsetof(NegativeSamples, count)));
        for (int c = 0; c < 3; ++c)
            fb.insert(kNegativeSums[c], slice(negatives.data(), Imf::FLOAT, xs, offsetof(NegativeSamples, sum) + size_t(c) * sizeof(float)));
    }
    writeAtomically(path, [&](const std::string &tmp) {
        Imf::OutputFile file(tmp.c_str(), header);
        file.setFrameBuffer(fb);
        file.writePixels(h);
    });
}

}  // namespace

void Film::write(const std::vector<std::string> &outputs, const RenderRecord &record, float exposure) const {
    Image mean = image();
    for (const auto &o : outputs) {
        if (fileExtension(o) != ".exr") {
            mean.write(o, exposure);
            continue;
        }
        try {
            writeExrAtomically(o, *this, mean, record);
        } catch (const std::exception &e) {
            throw std::runtime_error(o + ": cannot write image: " + e.what());
        }
    }
}

Film Film::readCheckpoint(const std::string &path, RenderRecord &rec) {
    try {
        checkRegularFile(path);
    } catch (const std::exception &e) {
        throw std::runtime_error(path + ": " + e.what());
    }
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header &hd = file.header();
        auto *seed = hd.findTypedAttribute<Imf::StringAttribute>(kSeed);
        auto *target = hd.findTypedAttribute<Imf::IntAttribute>(kTarget);
        auto *spp = hd.findTypedAttribute<Imf::IntAttribute>(kSpp);
        auto *scene = hd.findTypedAttribute<Imf::StringAttribute>(kScene);
        auto *full = hd.findTypedAttribute<Imf::V2iAttribute>(kFull);
        if (!seed || !target || !spp || !scene || !full)
            throw std::runtime_error("not an EXR written by musa render (no musa header attributes)");
        rec.seed = std::stoull(seed->value());
        rec.targetSpp = target->value();
        if (rec.targetSpp < 1) throw std::runtime_error("its spp (" + std::to_string(rec.targetSpp) + ") is not positive");
        rec.sceneHash = scene->value();
        rec.fullWidth = full->value().x;
        rec.fullHeight = full->value().y;
        rec.sampleBegin = 0;
        rec.sampleEnd = rec.targetSpp;
        if (auto *range = hd.findTypedAttribute<Imf::V2iAttribute>(kRange)) {
            rec.sampleBegin = range->value().x;
            rec.sampleEnd = range->value().y;
            if (rec.sampleBegin < 0 || rec.sampleBegin >= rec.sampleEnd || rec.sampleEnd > rec.targetSpp)
                throw std::runtime_error("sample range " + std::to_string(rec.sampleBegin) + ":" +
                                         std::to_string(rec.sampleEnd) + " outside 0:" + std::to_string(rec.targetSpp));
        }
        Imath::Box2i dw = hd.dataWindow();
        long long w = (long long)dw.max.x - dw.min.x + 1, h = (long long)dw.max.y - dw.min.y + 1;
        if (w <= 0 || h <= 0 || dw.min.x < 0 || dw.min.y < 0 || dw.max.x >= rec.fullWidth || dw.max.y >= rec.fullHeight)
            throw std::runtime_error("data window outside the recorded resolution");
        Film film(dw.min.x, dw.min.y, int(w), int(h));
        bool exact = hd.channels().findChannel("musa.sum.R") && hd.channels().findChannel("musa.spp");
        film.hasVariance_ = exact && hd.channels().findChannel("musa.sumsq.R");
        std::vector<Color3> mean(film.pixelCount());
        std::vector<uint32_t> counts(film.pixelCount(), uint32_t(std::max(0, spp->value())));
        Imf::FrameBuffer fb;
        ptrdiff_t origin = ptrdiff_t(dw.min.x) + ptrdiff_t(dw.min.y) * ptrdiff_t(w);
        auto slice = [&](void *base, Imf::PixelType t, size_t xs, size_t off) {
            char *p = static_cast<char *>(base) + off - origin * ptrdiff_t(xs);
            return Imf::Slice(t, p, xs, xs * size_t(w));
        };
        const char *rgb[] = {"R", "G", "B"}, *sums[] = {"musa.sum.R", "musa.sum.G", "musa.sum.B"},
                   *squares[] = {"musa.sumsq.R", "musa.sumsq.G", "musa.sumsq.B"};
        for (int c = 0; c < 3; ++c) {
            fb.insert(rgb[c], slice(mean.data(), Imf::FLOAT, sizeof(Color3), size_t(c) * sizeof(float)));
            if (exact) fb.insert(sums[c], slice(&film.sum(0), Imf::FLOAT, sizeof(Color3), size_t(c) * sizeof(float)));
            if (film.hasVariance_)
                fb.insert(squares[c], slice(&film.sumSq(0), Imf::FLOAT, sizeof(Color3), size_t(c) * sizeof(float)));
        }
        if (exact) fb.insert("musa.spp", slice(counts.data(), Imf::UINT, sizeof(uint32_t), 0));
        // Samples of weight -1 (a finished image resumes as if all its samples had weight 1).
        std::vector<NegativeSamples> negatives;
        if (exact && hd.channels().findChannel("musa.negative")) {
            for (const char *c : kNegativeSums)
                if (!hd.channels().findChannel(c)) throw std::runtime_error(std::string("no channel ") + c + " beside musa.negative");
            film.allowNegativeWeights();
            negatives.resize(film.pixelCount());
            const size_t xs = sizeof(NegativeSamples);
            fb.insert("musa.negative", slice(negatives.data(), Imf::UINT, xs, offsetof(NegativeSamples, count)));
            for (int c = 0; c < 3; ++c)
                fb.insert(kNegativeSums[c], slice(negatives.data(), Imf::FLOAT, xs, offsetof(NegativeSamples, sum) + size_t(c) * sizeof(float)));
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        for (size_t i = 0; i < film.pixelCount(); ++i) {
            film.count(i) = counts[i];
            if (!negatives.empty()) {
                if (negatives[i].count > counts[i] || !negatives[i].sum.isFinite())
                    throw std::runtime_error("a pixel's negative samples are more than its samples, or not finite");
                film.setNegative(i, negatives[i]);
            }
            if (!exact) film.sum(i) = mean[i] * float(counts[i]);
            if (!film.hasVariance_) film.sumSq(i) = film.sum(i) * film.sum(i) / float(std::max(counts[i], 1u));
            if (!film.sum(i).isFinite() || !film.sumSq(i).isFinite())
                throw std::runtime_error("stored radiance is not finite");
        }
        return film;
    } catch (const std::exception &e) {
        throw std::runtime_error(path + ": cannot read it as a render of musa: " + e.what());
    }
}

}  // namespace musa
