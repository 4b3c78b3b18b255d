#include "media/density_grid.h"
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace musa {

DensityGrid::DensityGrid(int nx, int ny, int nz, std::vector<float> values)
    : nx_(nx), ny_(ny), nz_(nz), v_(std::move(values)) {
    for (float v : v_) max_ = std::max(max_, v);
    int res[3] = {nx_, ny_, nz_};
    for (int a = 0; a < 3; ++a) blocks_[size_t(a)] = std::min(kBlocks, res[a]);
    blockMax_.assign(size_t(blocks_[0]) * size_t(blocks_[1]) * size_t(blocks_[2]), 0.0f);
    // Block b of an axis spans [b, b + 1) / blocks; lookups there interpolate the samples
    // from floor(lo * n - 0.5) to floor(hi * n - 0.5) + 1 (clamped), so its bound is their maximum.
    auto range = [&](int a, int b, int &lo, int &hi) {
        int n = res[a], nb = blocks_[size_t(a)];
        lo = std::max(0, int(std::floor(float(b) / float(nb) * float(n) - 0.5f)));
        hi = std::min(n - 1, int(std::floor(float(b + 1) / float(nb) * float(n) - 0.5f)) + 1);
    };
    for (int bz = 0; bz < blocks_[2]; ++bz)
        for (int by = 0; by < blocks_[1]; ++by)
            for (int bx = 0; bx < blocks_[0]; ++bx) {
                int x0, x1, y0, y1, z0, z1;
                range(0, bx, x0, x1), range(1, by, y0, y1), range(2, bz, z0, z1);
                float m = 0;
                for (int z = z0; z <= z1; ++z)
                    for (int y = y0; y <= y1; ++y)
                        for (int x = x0; x <= x1; ++x) m = std::max(m, at(x, y, z));
                blockMax_[(size_t(bz) * size_t(blocks_[1]) + size_t(by)) * size_t(blocks_[0]) + size_t(bx)] = m;
            }
}

float DensityGrid::lookup(const Vec3f &p) const {
    if (!(p.x >= 0 && p.x <= 1 && p.y >= 0 && p.y <= 1 && p.z >= 0 && p.z <= 1)) return 0;
    int i[3];
    float f[3];
    int res[3] = {nx_, ny_, nz_};
    for (int a = 0; a < 3; ++a) {
        float x = p[a] * float(res[a]) - 0.5f;
        float fl = std::floor(x);
        i[a] = int(fl);
        f[a] = x - fl;
    }
    auto v = [&](int dx, int dy, int dz) {
        return at(std::clamp(i[0] + dx, 0, nx_ - 1), std::clamp(i[1] + dy, 0, ny_ - 1), std::clamp(i[2] + dz, 0, nz_ - 1));
    };
    auto lerp = [](float t, float a, float b) { return a + t * (b - a); };
    float c00 = lerp(f[0], v(0, 0, 0), v(1, 0, 0)), c10 = lerp(f[0], v(0, 1, 0), v(1, 1, 0));
    float c01 = lerp(f[0], v(0, 0, 1), v(1, 0, 1)), c11 = lerp(f[0], v(0, 1, 1), v(1, 1, 1));
    return std::max(0.0f, lerp(f[2], lerp(f[1], c00, c10), lerp(f[1], c01, c11)));
}

namespace {

template <class T>
void readRaw(std::ifstream &in, T &v, const char *what) {
    if (!in.read(reinterpret_cast<char *>(&v), sizeof v))
        throw std::runtime_error(std::string("truncated header (at the ") + what + ")");
}

}  // namespace

VolFile readVolFile(const std::filesystem::path &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open");
    char magic[3];
    uint8_t version = 0;
    if (!in.read(magic, 3) || std::memcmp(magic, "VOL", 3) != 0)
        throw std::runtime_error("not a volume file (expected it to start with \"VOL\")");
    readRaw(in, version, "version");
    if (version != 3) throw std::runtime_error("version " + std::to_string(version) + " (expected 3)");
    int32_t encoding, res[3], channels;
    readRaw(in, encoding, "encoding");
    if (encoding != 1) throw std::runtime_error("encoding " + std::to_string(encoding) + " (expected 1, float32)");
    for (auto &r : res) readRaw(in, r, "resolution");
    readRaw(in, channels, "channel count");
    if (channels != 1) throw std::runtime_error(std::to_string(channels) + " channels (expected a single-channel density)");
    VolFile vol;
    for (int a = 0; a < 3; ++a) {
        if (res[a] < 1 || res[a] > 4096)
            throw std::runtime_error("resolution " + std::to_string(res[0]) + "x" + std::to_string(res[1]) + "x" +
                                     std::to_string(res[2]) + " (expected 1 to 4096 per axis)");
        vol.resolution[size_t(a)] = res[a];
    }
    float box[6];
    for (auto &b : box) readRaw(in, b, "bounding box");
    vol.boundsMin = Vec3f(box[0], box[1], box[2]);
    vol.boundsMax = Vec3f(box[3], box[4], box[5]);
    size_t n = size_t(res[0]) * size_t(res[1]) * size_t(res[2]);
    // Check the file holds them before allocating (a header may claim 4096^3 values).
    std::streamoff at = in.tellg();
    in.seekg(0, std::ios::end);
    std::streamoff size = in.tellg();
    in.seekg(at);
    if (size - at < std::streamoff(n * sizeof(float)))
        throw std::runtime_error("truncated: expected " + std::to_string(n) + " values");
    vol.values.resize(n);
    if (!in.read(reinterpret_cast<char *>(vol.values.data()), std::streamsize(n * sizeof(float))))
        throw std::runtime_error("truncated: expected " + std::to_string(n) + " values");
    return vol;
}

void writeVolFile(const std::filesystem::path &path, const VolFile &vol) {
    std::ofstream out(path, std::ios::binary);
    out.write("VOL", 3);
    uint8_t version = 3;
    int32_t encoding = 1, channels = 1;
    out.write(reinterpret_cast<const char *>(&version), 1);
    out.write(reinterpret_cast<const char *>(&encoding), 4);
    for (int r : vol.resolution) {
        int32_t v = r;
        out.write(reinterpret_cast<const char *>(&v), 4);
    }
    out.write(reinterpret_cast<const char *>(&channels), 4);
    float box[6] = {vol.boundsMin.x, vol.boundsMin.y, vol.boundsMin.z, vol.boundsMax.x, vol.boundsMax.y, vol.boundsMax.z};
    out.write(reinterpret_cast<const char *>(box), sizeof box);
    out.write(reinterpret_cast<const char *>(vol.values.data()), std::streamsize(vol.values.size() * sizeof(float)));
    if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace musa
