#include "core/image.h"
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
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

namespace musa {

std::string fileExtension(const std::string &path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (auto &c : ext) c = char(std::tolower((unsigned char)c));
    return ext;
}

namespace {

Image readExr(const std::string &path) {
    try {
        Imf::InputFile file(path.c_str());
        Imath::Box2i dw = file.header().dataWindow();
        int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
        if (w <= 0 || h <= 0) throw std::runtime_error("empty data window");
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

Image readPfm(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open file");
    std::string magic;
    int w = 0, h = 0;
    double scale = 0;
    in >> magic >> w >> h >> scale;
    in.get();
    if ((magic != "PF" && magic != "Pf") || w <= 0 || h <= 0 || w > 65536 || h > 65536 || scale == 0)
        throw std::runtime_error("not a valid PFM header");
    int nc = magic == "PF" ? 3 : 1;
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

Image readStb(const std::string &path, bool raw) {
    int w, h, n;
    bool hdr = stbi_is_hdr(path.c_str());
    if (hdr) {
        std::unique_ptr<float, void (*)(void *)> data(stbi_loadf(path.c_str(), &w, &h, &n, 3), stbi_image_free);
        if (!data) throw std::runtime_error(std::string("cannot decode image: ") + stbi_failure_reason());
        Image img(w, h);
        const float *p = data.get();
        for (size_t i = 0; i < size_t(w) * h; ++i) img.pixels()[i] = Color3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
        return img;
    }
    std::unique_ptr<unsigned char, void (*)(void *)> data(stbi_load(path.c_str(), &w, &h, &n, 3), stbi_image_free);
    if (!data) throw std::runtime_error(std::string("cannot decode image: ") + stbi_failure_reason());
    float lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = raw ? i / 255.0f : srgbToLinear(i / 255.0f);
    Image img(w, h);
    const unsigned char *p = data.get();
    for (size_t i = 0; i < size_t(w) * h; ++i) img.pixels()[i] = Color3(lut[p[3 * i]], lut[p[3 * i + 1]], lut[p[3 * i + 2]]);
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

Image Image::read(const std::string &path, bool raw) {
    if (!std::filesystem::exists(path)) throw std::runtime_error("file not found: " + path);
    std::string ext = fileExtension(path);
    try {
        if (ext == ".exr") return readExr(path);
        if (ext == ".pfm") return readPfm(path);
        return readStb(path, raw);
    } catch (const std::runtime_error &e) {
        throw std::runtime_error(path + ": " + e.what());
    }
}

void Image::write(const std::string &path, float exposure) const {
    std::string ext = fileExtension(path);
    if (ext != ".exr" && ext != ".png" && ext != ".hdr" && ext != ".pfm")
        throw std::runtime_error(path + ": unknown image format '" + ext + "' (expected .exr, .png, .hdr or .pfm)");
    std::filesystem::path target(path);
    if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
    // Temporary name in the same folder (so rename is atomic), keeping the extension
    // because some writers choose the format from it.
    std::string tmpName(".");
    tmpName += target.stem().string();
    tmpName += ".tmp" + std::to_string(::getpid());
    tmpName += ext;
    std::string tmp = (target.parent_path() / tmpName).string();
    try {
        if (ext == ".exr") {
            writeExr(*this, tmp);
        } else if (ext == ".pfm") {
            writePfm(*this, tmp);
        } else if (ext == ".hdr") {
            if (!stbi_write_hdr(tmp.c_str(), width_, height_, 3, reinterpret_cast<const float *>(pixels_.data())))
                throw std::runtime_error("write failed");
        } else {
            float mult = std::exp2(exposure);
            std::vector<unsigned char> bytes(pixels_.size() * 3);
            for (size_t i = 0; i < pixels_.size(); ++i)
                for (int c = 0; c < 3; ++c) {
                    float v = pixels_[i][c] * mult;
                    if (!std::isfinite(v)) v = 0;
                    v = clamp(linearToSrgb(clamp(v, 0, 1)), 0, 1);
                    bytes[3 * i + c] = (unsigned char)std::lround(v * 255);
                }
            if (!stbi_write_png(tmp.c_str(), width_, height_, 3, bytes.data(), width_ * 3))
                throw std::runtime_error("write failed");
        }
        std::filesystem::rename(tmp, target);
    } catch (const std::exception &e) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error(path + ": cannot write image: " + e.what());
    }
}

}  // namespace musa
