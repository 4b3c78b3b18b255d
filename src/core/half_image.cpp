#include "core/half_image.h"
#include <algorithm>
#include <cmath>

namespace musa {

namespace {
/// The half (as bits) whose value times 2^112 is f, for f >= 0 finite whose value a half
/// holds after that scaling; false when it would have to round (or is out of range).
bool encodeExact(float f, uint16_t &h) {
    if (f == 0) {  // -0 too
        h = 0;
        return true;
    }
    float x = f * 0x1p-112f;  // exact unless it falls among the denormals, checked below
    uint32_t u;
    std::memcpy(&u, &x, sizeof u);
    if ((u & 0x1fffu) != 0 || (u >> 13) >= 0x7c00u) return false;  // low bits lost; beyond half's range
    h = uint16_t(u >> 13);
    return true;
}
}  // namespace

HalfImage HalfImage::exactCopy(const Image &img) {
    HalfImage out;
    float maxValue = 0;
    for (const Color3 &c : img.pixels())
        for (int k = 0; k < 3; ++k) {
            if (!(c[k] >= 0) || !std::isfinite(c[k])) return {};  // also rejects NaN
            maxValue = std::max(maxValue, c[k]);
        }
    // Scale by 2^k so the largest value sits just under half's largest (65504): dim
    // maps keep their small values out of half's subnormals, bright ones fit at all.
    int k = maxValue > 0 ? int(std::floor(std::log2(65504.0 / double(maxValue)))) : 0;
    if (maxValue > 0 && std::ldexp(double(maxValue), k) > 65504) --k;  // log2 rounding
    // The decoding factor 2^(112 - k) must be a normal float.
    if (112 - k > 127 || 112 - k < -126) return {};
    out.factor_ = std::ldexp(1.0f, 112 - k);
    out.width_ = img.width();
    out.height_ = img.height();
    out.bits_.resize(3 * img.pixels().size());
    for (size_t i = 0; i < img.pixels().size(); ++i)
        for (int c = 0; c < 3; ++c) {
            float v = img.pixels()[i][c];
            uint16_t h;
            if (!encodeExact(std::ldexp(v, k), h)) return {};
            out.bits_[3 * i + size_t(c)] = h;
            if (out.decode(h) != v) return {};  // e.g. ldexp rounded v among the denormals
        }
    return out;
}

}  // namespace musa
