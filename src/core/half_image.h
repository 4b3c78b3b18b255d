// RGB texels in 6 bytes instead of 12: IEEE half floats times one power-of-two factor,
// for images that are read often and at random (the environment map, whose lookups and
// sampling are bound by cache misses). Built only when it holds every texel exactly, so
// switching to it never changes a value: true of Radiance .hdr files (8-bit mantissas
// under one shared exponent fit half's 11 bits) and of half-float EXRs, whose range the
// factor moves to fit half's (up to 65504).
#pragma once
#include <cstdint>
#include <cstring>
#include <vector>
#include "core/image.h"

namespace musa {

class HalfImage {
public:
    HalfImage() = default;
    /// The image in half precision, or an empty HalfImage if some texel would not come
    /// back bit for bit (or is negative, infinite or NaN).
    static HalfImage exactCopy(const Image &img);

    bool empty() const { return bits_.empty(); }
    int width() const { return width_; }
    int height() const { return height_; }
    Color3 at(int x, int y) const {
        const uint16_t *t = &bits_[3 * (size_t(y) * size_t(width_) + size_t(x))];
        return Color3(decode(t[0]), decode(t[1]), decode(t[2]));
    }
    /// Where texel (x, y) is held (texels of a row are contiguous).
    const void *address(int x, int y) const { return &bits_[3 * (size_t(y) * size_t(width_) + size_t(x))]; }
    /// Bytes held.
    size_t bytes() const { return bits_.size() * sizeof(uint16_t); }

private:
    /// A non-negative half's exponent and mantissa, shifted to a float's places, read as a
    /// float: 2^-112 of the half's value (a subnormal half gives a denormal float, exactly
    /// too); the factor undoes that and the image's power-of-two scaling in one product.
    float decode(uint16_t h) const {
        uint32_t u = uint32_t(h) << 13;
        float f;
        std::memcpy(&f, &u, sizeof f);
        return f * factor_;
    }
    std::vector<uint16_t> bits_;  // 3 per texel, rows from the top
    int width_ = 0, height_ = 0;
    float factor_ = 0;
};

}  // namespace musa
