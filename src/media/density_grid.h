// A scalar density on a regular grid over the unit cube [0, 1]^3, as pbrt-v4's
// uniformgrid medium and Mitsuba 3's gridvolume hold it: values at cell centres
// ((i + 0.5) / nx, ...), x fastest, looked up trilinearly (clamped to the outer cell
// centres inside the cube, 0 outside it). A coarse grid of per-block maxima bounds the
// density along a ray, so free-flight sampling through sparse volumes takes long steps
// where they are empty (pbrt-v4's majorant grid).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>
#include "core/vector.h"

namespace musa {

class DensityGrid {
public:
    /// `values` has nx * ny * nz entries, x fastest; all finite and >= 0 (checked by the loader).
    DensityGrid(int nx, int ny, int nz, std::vector<float> values);

    /// The density at p in grid space (the unit cube).
    float lookup(const Vec3f &p) const;
    float maxValue() const { return max_; }
    std::array<int, 3> resolution() const { return {nx_, ny_, nz_}; }

    /// The coarse bound: blocks of the cube, each holding the maximum density that
    /// trilinear lookup can return inside it.
    static constexpr int kBlocks = 16;
    int blocks(int axis) const { return blocks_[size_t(axis)]; }
    float blockMax(int x, int y, int z) const {
        return blockMax_[(size_t(z) * size_t(blocks_[1]) + size_t(y)) * size_t(blocks_[0]) + size_t(x)];
    }

    /// Calls f(ta, tb, bound) for the pieces [ta, tb) of [t0, t1) of the grid-space ray
    /// o + t d (d need not be unit) that cross one block each, in order, with the block's
    /// maximum density, until f returns false (Amanatides and Woo's traversal). The ray
    /// piece must lie inside the cube (clip it first).
    template <class F>
    void forEachBlock(const Vec3f &o, const Vec3f &d, float t0, float t1, F &&f) const;

private:
    float at(int x, int y, int z) const { return v_[(size_t(z) * size_t(ny_) + size_t(y)) * size_t(nx_) + size_t(x)]; }
    int nx_, ny_, nz_;
    std::vector<float> v_;
    float max_ = 0;
    std::array<int, 3> blocks_{};
    std::vector<float> blockMax_;
};

template <class F>
void DensityGrid::forEachBlock(const Vec3f &o, const Vec3f &d, float t0, float t1, F &&f) const {
    if (!(t0 < t1)) return;
    int cell[3], step[3], end[3];
    float next[3], delta[3];
    Vec3f p = o + d * t0;
    for (int a = 0; a < 3; ++a) {
        int n = blocks_[size_t(a)];
        float x = std::fmin(std::fmax(p[a] * float(n), 0.0f), float(n));  // (NaN becomes 0)
        cell[a] = std::min(int(x), n - 1);
        if (d[a] > 0) {
            step[a] = 1, end[a] = n;
            next[a] = t0 + (float(cell[a] + 1) - x) / (d[a] * float(n));
            delta[a] = 1 / (d[a] * float(n));
        } else if (d[a] < 0) {
            step[a] = -1, end[a] = -1;
            next[a] = t0 + (float(cell[a]) - x) / (d[a] * float(n));
            delta[a] = -1 / (d[a] * float(n));
        } else {
            step[a] = 0, end[a] = -2;
            next[a] = INFINITY;
            delta[a] = INFINITY;
        }
    }
    float t = t0;
    for (;;) {
        int a = next[0] < next[1] ? (next[0] < next[2] ? 0 : 2) : (next[1] < next[2] ? 1 : 2);
        float tb = std::min(next[a], t1);
        if (tb > t && !f(t, tb, blockMax(cell[0], cell[1], cell[2]))) return;
        if (tb >= t1) return;
        t = tb;
        cell[a] += step[a];
        if (cell[a] == end[a]) return;
        next[a] += delta[a];
    }
}

/// A grid read from a Mitsuba volume file (.vol: "VOL", version 3, float32, one channel),
/// with the bounding box its header gives. Throws std::runtime_error saying what is wrong.
struct VolFile {
    std::array<int, 3> resolution{};
    std::vector<float> values;
    Vec3f boundsMin, boundsMax;
};
VolFile readVolFile(const std::filesystem::path &path);
/// A float grid read from an OpenVDB file (.vdb, as Blender writes smoke and fire caches):
/// the grid called `name` (if empty: "density", Blender's name, or else the file's only
/// float grid), densified over its active voxels, with the box their cells fill. Its voxels must be
/// axis-aligned (scale and translation only). Throws std::runtime_error saying what is wrong.
VolFile readVdbFile(const std::filesystem::path &path, const std::string &name);
/// Writes one (for tests and asset scripts' checks).
void writeVolFile(const std::filesystem::path &path, const VolFile &vol);

}  // namespace musa
