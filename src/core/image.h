// RGB float images: reading (PNG, JPEG, HDR, EXR, PFM) and writing (EXR, PNG, HDR, PFM).
#pragma once
#include <string>
#include <vector>
#include "core/vector.h"

namespace musa {

class Image {
public:
    Image() = default;
    Image(int width, int height, Color3 fill = Color3(0))
        : width_(width), height_(height), pixels_(size_t(width) * height, fill) {}

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return pixels_.empty(); }
    Color3 &at(int x, int y) { return pixels_[size_t(y) * width_ + x]; }
    const Color3 &at(int x, int y) const { return pixels_[size_t(y) * width_ + x]; }
    const std::vector<Color3> &pixels() const { return pixels_; }
    std::vector<Color3> &pixels() { return pixels_; }

    /// Reads an image; 8-bit formats are decoded from sRGB to linear unless `raw`.
    /// Throws std::runtime_error naming the file on failure.
    static Image read(const std::string &path, bool raw = false);
    /// Decodes image file bytes; the format is recognised by its magic bytes, else by
    /// `ext` (".exr", ".pfm", ".hdr", ".png", ...). Throws std::runtime_error.
    static Image decode(const std::string &bytes, const std::string &ext, bool raw = false);
    /// Decodes a PNG, JPEG or BMP file's bytes with its alpha channel, which goes into
    /// `alpha` as grey (never sRGB-decoded; 1 where the file has none).
    static Image decodeWithAlpha(const std::string &bytes, bool raw, Image &alpha);
    /// Writes by extension (.exr linear float, .png/.jpg sRGB 8-bit clamped, .hdr, .pfm).
    /// The file is written to a temporary name and renamed, so an existing image
    /// is replaced only by a complete one. `exposure` (stops) scales PNG output only.
    void write(const std::string &path, float exposure = 0) const;
    /// sRGB-encoded 8-bit RGB, clamped, after scaling by 2^exposure; NaN/Inf become 0.
    std::vector<unsigned char> toSrgb8(float exposure = 0) const;
    /// The bytes of a PNG file of toSrgb8(exposure), as write() would store.
    std::string encodePng(float exposure = 0) const;

private:
    int width_ = 0, height_ = 0;
    std::vector<Color3> pixels_;  // row 0 at the top
};

/// .exr, .png, .jpg/.jpeg, .hdr or .pfm.
bool isWritableImageExtension(const std::string &ext);
/// .png, .jpg/.jpeg: written sRGB-encoded, clamped, after Image::write's exposure.
bool isEightBitImageExtension(const std::string &ext);

/// Lower-case extension of a path including the dot ("" if none).
std::string fileExtension(const std::string &path);

}  // namespace musa
