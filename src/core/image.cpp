#include "core/image.h"
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <stb_image.h>
#include <stb_image_write.h>
#include <unistd.h>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include "core/color.h"
#include "core/resources.h"

namespace musa {

std::string fileExtension(const std::string &path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (auto &c : ext) c = char(std::tolower((unsigned char)c));
    return ext;
}

namespace {

/// Refuses images whose pixels would not fit in memory, before allocating them.
void checkImageSize(long long w, long long h) {
    if (w <= 0 || h <= 0) throw std::runtime_error("image has no pixels");
    if (w > (1 << 20) || h > (1 << 20))
        throw std::runtime_error("image is " + std::to_string(w) + "x" + std::to_string(h) +
                                 ", more than 1048576 pixels on a side");
    checkMemory(uint64_t(w) * uint64_t(h) * 2 * sizeof(Color3),
                "a " + std::to_string(w) + "x" + std::to_string(h) + " image");
}

/// OpenEXR input from bytes in memory.
class MemoryIStream : public Imf::IStream {
public:
    explicit MemoryIStream(const std::string &data) : Imf::IStream("memory"), data_(data) {}
    bool read(char c[], int n) override {
        // (A corrupt offset table can seek anywhere: pos_ + n must not wrap around.)
        if (n < 0 || pos_ > data_.size() || uint64_t(n) > data_.size() - pos_)
            throw std::runtime_error("EXR file is truncated");
        std::memcpy(c, data_.data() + pos_, size_t(n));
        pos_ += uint64_t(n);
        return pos_ < data_.size();
    }
    uint64_t tellg() override { return pos_; }
    void seekg(uint64_t pos) override { pos_ = pos; }
    void clear() override {}

private:
    const std::string &data_;
    uint64_t pos_ = 0;
};

Image readExr(const std::string &data) {
    try {
        MemoryIStream stream(data);
        Imf::InputFile file(stream);
        Imath::Box2i dw = file.header().dataWindow();
        long long w = (long long)dw.max.x - dw.min.x + 1, h = (long long)dw.max.y - dw.min.y + 1;
        if (w <= 0 || h <= 0) throw std::runtime_error("empty data window");
        checkImageSize(w, h);
        const Imf::ChannelList &ch = file.header().channels();
        bool hasRgb = ch.findChannel("R") && ch.findChannel("G") && ch.findChannel("B");
        bool hasY = ch.findChannel("Y") != nullptr;
        if (!hasRgb && !hasY) throw std::runtime_error("no R,G,B or Y channels");
        std::vector<float> buf(size_t(w) * h * 3, 0.0f);
        Imf::FrameBuffer fb;
        char *base = reinterpret_cast<char *>(buf.data()) -
                     (ptrdiff_t(dw.min.x) + ptrdiff_t(dw.min.y) * w) * 3 * ptrdiff_t(sizeof(float));
        size_t xs = 3 * sizeof(float), ys = xs * w;
        if (hasRgb) {
            fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
            fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys));
            fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
        } else {
            fb.insert("Y", Imf::Slice(Imf::FLOAT, base, xs, ys));
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        Image img(w, h);
        for (size_t i = 0; i < size_t(w) * h; ++i) {
            float r = buf[3 * i], g = hasRgb ? buf[3 * i + 1] : r, b = hasRgb ? buf[3 * i + 2] : r;
            img.pixels()[i] = Color3(r, g, b);
        }
        return img;
    } catch (const std::exception &e) {
        throw std::runtime_error(std::string("cannot read EXR: ") + e.what());
    }
}

Image readPfm(const std::string &bytes) {
    std::istringstream in(bytes);
    std::string magic;
    int w = 0, h = 0;
    double scale = 0;
    in >> magic >> w >> h >> scale;
    in.get();
    if ((magic != "PF" && magic != "Pf") || w <= 0 || h <= 0 || w > 65536 || h > 65536 || scale == 0)
        throw std::runtime_error("not a valid PFM header");
    int nc = magic == "PF" ? 3 : 1;
    if (!in || bytes.size() - size_t(in.tellg()) < size_t(w) * h * nc * sizeof(float))
        throw std::runtime_error("PFM file is truncated");
    checkImageSize(w, h);
    std::vector<float> data(size_t(w) * h * nc);
    in.read(reinterpret_cast<char *>(data.data()), std::streamsize(data.size() * sizeof(float)));
    if (!in) throw std::runtime_error("PFM file is truncated");
    bool bigEndian = scale > 0;
    if (bigEndian)
        for (float &f : data) {
            uint32_t u;
            std::memcpy(&u, &f, 4);
            u = __builtin_bswap32(u);
            std::memcpy(&f, &u, 4);
        }
    Image img(w, h);
    for (int y = 0; y < h; ++y)  // PFM stores the bottom row first
        for (int x = 0; x < w; ++x) {
            const float *p = &data[(size_t(h - 1 - y) * w + x) * nc];
            img.at(x, y) = nc == 3 ? Color3(p[0], p[1], p[2]) : Color3(p[0]);
        }
    return img;
}

// Radiance RGBE (.hdr), flat or run-length encoded scanlines, top row first. Written
// here rather than taken from stb_image, whose reader (Debian 12) never returns on some
// truncated files; every read here is bounds-checked.
Image readHdr(const std::string &bytes) {
    std::istringstream in(bytes);
    std::string line;
    if (!std::getline(in, line) || line.rfind("#?", 0) != 0) throw std::runtime_error("not a Radiance HDR file");
    for (int i = 0;; ++i) {
        if (!std::getline(in, line) || i > 1000) throw std::runtime_error("HDR header is truncated");
        if (line.empty() || line == "\r") break;
        if (line.rfind("FORMAT=", 0) == 0 && line.find("32-bit_rle_rgbe") == std::string::npos)
            throw std::runtime_error("unsupported HDR format " + line.substr(7));
    }
    if (!std::getline(in, line)) throw std::runtime_error("HDR resolution line is missing");
    char ya[3] = {}, xa[3] = {};
    long long h = 0, w = 0;
    if (std::sscanf(line.c_str(), "%2s %lld %2s %lld", ya, &h, xa, &w) != 4 || std::string(ya) != "-Y" ||
        std::string(xa) != "+X")
        throw std::runtime_error("unsupported HDR orientation \"" + line + "\" (expected -Y H +X W)");
    checkImageSize(w, h);
    size_t pos = size_t(in.tellg());
    const std::string &data = bytes;
    auto byte = [&]() -> unsigned char {
        if (pos >= data.size()) throw std::runtime_error("HDR pixel data is truncated");
        return (unsigned char)data[pos++];
    };
    Image img{int(w), int(h)};
    std::vector<unsigned char> scan(size_t(w) * 4);
    for (long long y = 0; y < h; ++y) {
        unsigned char b0 = byte(), b1 = byte(), b2 = byte(), b3 = byte();
        bool rle = b0 == 2 && b1 == 2 && !(b2 & 0x80) && w >= 8 && w < 32768;
        if (rle) {
            if (((long long)b2 << 8 | b3) != w) throw std::runtime_error("HDR scanline width mismatch");
            for (int c = 0; c < 4; ++c) {
                long long x = 0;
                while (x < w) {
                    unsigned char n = byte();
                    if (n > 128) {  // a run
                        n -= 128;
                        unsigned char v = byte();
                        if (x + n > w) throw std::runtime_error("HDR run overflows its scanline");
                        for (int k = 0; k < n; ++k) scan[size_t(x++) * 4 + c] = v;
                    } else {
                        if (n == 0 || x + n > w) throw std::runtime_error("HDR scanline is corrupt");
                        for (int k = 0; k < n; ++k) scan[size_t(x++) * 4 + c] = byte();
                    }
                }
            }
        } else {  // flat pixels (the 4 bytes already read are the first one)
            scan[0] = b0, scan[1] = b1, scan[2] = b2, scan[3] = b3;
            for (size_t i = 4; i < scan.size(); ++i) scan[i] = byte();
        }
        for (long long x = 0; x < w; ++x) {
            const unsigned char *p = &scan[size_t(x) * 4];
            float f = p[3] ? std::ldexp(1.0f, int(p[3]) - 136) : 0.0f;
            img.at(int(x), int(y)) = Color3(p[0] * f, p[1] * f, p[2] * f);
        }
    }
    return img;
}

/// PNG, JPEG and BMP through stb_image (recognised by their magic bytes; stb's other
/// decoders are not used). With `alpha`, the alpha channel too (1 where there is none).
Image readStb(const std::string &bytes, bool raw, Image *alpha = nullptr) {
    auto magic = [&](const char *m, size_t n) { return bytes.size() >= n && std::memcmp(bytes.data(), m, n) == 0; };
    bool png = magic("\x89PNG\r\n\x1a\n", 8), jpeg = magic("\xff\xd8\xff", 3), bmp = magic("BM", 2);
    if (!png && !jpeg && !bmp) throw std::runtime_error("not a PNG, JPEG, BMP, HDR, EXR or PFM image");
    if (png && bytes.size() >= 24 && std::memcmp(bytes.data() + 12, "IHDR", 4) == 0) {
        // check the size in the header first (stb refuses big ones with a vague message)
        auto be = [&](size_t o) {
            auto b = [&](size_t i) { return (long long)(unsigned char)bytes[o + i]; };
            return b(0) << 24 | b(1) << 16 | b(2) << 8 | b(3);
        };
        checkImageSize(be(16), be(20));
    }
    if (bytes.size() > size_t(INT32_MAX)) throw std::runtime_error("image file is too large");
    const auto *buf = reinterpret_cast<const stbi_uc *>(bytes.data());
    int len = int(bytes.size());
    int w, h, n;
    if (!stbi_info_from_memory(buf, len, &w, &h, &n))
        throw std::runtime_error(std::string("cannot decode image: ") + stbi_failure_reason());
    checkImageSize(w, h);
    const int nc = alpha ? 4 : 3;
    std::unique_ptr<unsigned char, void (*)(void *)> data(stbi_load_from_memory(buf, len, &w, &h, &n, nc), stbi_image_free);
    if (!data) throw std::runtime_error(std::string("cannot decode image: ") + stbi_failure_reason());
    float lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = raw ? i / 255.0f : srgbToLinear(i / 255.0f);
    Image img(w, h);
    const unsigned char *p = data.get();
    for (size_t i = 0; i < size_t(w) * h; ++i)
        img.pixels()[i] = Color3(lut[p[nc * i]], lut[p[nc * i + 1]], lut[p[nc * i + 2]]);
    if (alpha) {
        *alpha = Image(w, h);
        for (size_t i = 0; i < size_t(w) * h; ++i) alpha->pixels()[i] = Color3(p[4 * i + 3] / 255.0f);
    }
    return img;
}

void writeExr(const Image &img, const std::string &path) {
    int w = img.width(), h = img.height();
    Imf::Header header(w, h);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.channels().insert("R", Imf::Channel(Imf::FLOAT));
    header.channels().insert("G", Imf::Channel(Imf::FLOAT));
    header.channels().insert("B", Imf::Channel(Imf::FLOAT));
    Imf::OutputFile file(path.c_str(), header);
    Imf::FrameBuffer fb;
    char *base = const_cast<char *>(reinterpret_cast<const char *>(img.pixels().data()));
    size_t xs = sizeof(Color3), ys = xs * w;
    fb.insert("R", Imf::Slice(Imf::FLOAT, base, xs, ys));
    fb.insert("G", Imf::Slice(Imf::FLOAT, base + sizeof(float), xs, ys));
    fb.insert("B", Imf::Slice(Imf::FLOAT, base + 2 * sizeof(float), xs, ys));
    file.setFrameBuffer(fb);
    file.writePixels(h);
}

void writePfm(const Image &img, const std::string &path) {
    std::ofstream out(path, std::ios::binary);
    out << "PF\n" << img.width() << " " << img.height() << "\n-1\n";
    for (int y = img.height() - 1; y >= 0; --y)
        out.write(reinterpret_cast<const char *>(&img.at(0, y)), std::streamsize(sizeof(Color3) * img.width()));
    if (!out) throw std::runtime_error("write failed");
}

}  // namespace

Image Image::decode(const std::string &bytes, const std::string &ext, bool raw) {
    // By content where it is unambiguous, else by extension.
    if (bytes.rfind("\x76\x2f\x31\x01", 0) == 0) return readExr(bytes);
    if (bytes.rfind("#?", 0) == 0) return readHdr(bytes);
    if (bytes.rfind("PF", 0) == 0 || bytes.rfind("Pf", 0) == 0) return readPfm(bytes);
    if (ext == ".exr") return readExr(bytes);
    if (ext == ".pfm") return readPfm(bytes);
    if (ext == ".hdr" || ext == ".pic") return readHdr(bytes);
    return readStb(bytes, raw);
}

Image Image::decodeWithAlpha(const std::string &bytes, bool raw, Image &alpha) {
    return readStb(bytes, raw, &alpha);
}

Image Image::read(const std::string &path, bool raw) {
    try {
        return decode(readFileBytes(path), fileExtension(path), raw);
    } catch (const FileError &e) {
        if (e.kind == FileError::NotFound) throw std::runtime_error("file not found: " + path);
        throw std::runtime_error(path + ": " + e.what());
    } catch (const std::exception &e) {
        throw std::runtime_error(path + ": " + e.what());
    }
}

bool isEightBitImageExtension(const std::string &ext) { return ext == ".png" || ext == ".jpg" || ext == ".jpeg"; }

bool isWritableImageExtension(const std::string &ext) {
    return ext == ".exr" || ext == ".hdr" || ext == ".pfm" || isEightBitImageExtension(ext);
}

std::vector<unsigned char> Image::toSrgb8(float exposure) const {
    float mult = std::exp2(exposure);
    std::vector<unsigned char> bytes(pixels_.size() * 3);
    for (size_t i = 0; i < pixels_.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            float v = pixels_[i][c] * mult;
            if (!std::isfinite(v)) v = 0;
            v = clamp(linearToSrgb(clamp(v, 0, 1)), 0, 1);
            bytes[3 * i + c] = (unsigned char)std::lround(v * 255);
        }
    return bytes;
}

std::string Image::encodePng(float exposure) const {
    if (empty()) throw std::runtime_error("cannot encode an empty image");
    std::vector<unsigned char> bytes = toSrgb8(exposure);
    std::string out;
    auto append = [](void *context, void *data, int size) {
        static_cast<std::string *>(context)->append(static_cast<const char *>(data), size_t(size));
    };
    if (!stbi_write_png_to_func(append, &out, width_, height_, 3, bytes.data(), width_ * 3))
        throw std::runtime_error("PNG encoding failed");
    return out;
}

void Image::write(const std::string &path, float exposure) const {
    std::string ext = fileExtension(path);
    if (!isWritableImageExtension(ext))
        throw std::runtime_error(path + ": unknown image format '" + ext + "' (expected .exr, .png, .jpg, .hdr or .pfm)");
    try {
        writeAtomically(path, [&](const std::string &tmp) {
            if (ext == ".exr") {
                writeExr(*this, tmp);
            } else if (ext == ".pfm") {
                writePfm(*this, tmp);
            } else if (ext == ".hdr") {
                if (!stbi_write_hdr(tmp.c_str(), width_, height_, 3, reinterpret_cast<const float *>(pixels_.data())))
                    throw std::runtime_error("write failed");
            } else if (ext == ".png") {
                std::vector<unsigned char> bytes = toSrgb8(exposure);
                if (!stbi_write_png(tmp.c_str(), width_, height_, 3, bytes.data(), width_ * 3))
                    throw std::runtime_error("write failed");
            } else {
                std::vector<unsigned char> bytes = toSrgb8(exposure);
                if (!stbi_write_jpg(tmp.c_str(), width_, height_, 3, bytes.data(), 95)) throw std::runtime_error("write failed");
            }
        });
    } catch (const std::exception &e) {
        throw std::runtime_error(path + ": cannot write image: " + e.what());
    }
}

}  // namespace musa
