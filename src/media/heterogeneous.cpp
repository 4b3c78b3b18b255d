#include <algorithm>
#include <cmath>
#include "media/factories.h"

namespace musa {

MediumPtr createHeterogeneousMedium(const Props &p) {
    Color3 sigmaA, sigmaS;
    readCoefficients(p, Color3(1), sigmaA, sigmaS);
    std::array<int, 3> res{};
    std::vector<float> values;
    Vec3f lo(0), hi(1);
    if (p.has({"filename"})) {
        if (p.has({"values"}) || p.has({"resolution"}))
            p.fail("expected either a \"filename\" or \"resolution\" with \"values\", not both", {"values", "resolution"});
        std::string written = p.getString({"filename"});
        std::filesystem::path resolved = p.source().resolve(written);
        if (!std::filesystem::exists(resolved))
            p.fail("file \"" + written + "\" not found (looked for " + resolved.string() + ")", {"filename"});
        bool vdb = resolved.extension() == ".vdb";
        std::string gridName = vdb ? p.getString({"grid"}, "") : "";
        VolFile vol;
        try {
            vol = vdb ? readVdbFile(resolved, gridName) : readVolFile(resolved);
        } catch (const std::exception &e) {
            p.fail("cannot read volume \"" + written + "\" (" + resolved.string() + "): " + e.what(), {"filename"});
        }
        res = vol.resolution;
        values = std::move(vol.values);
        lo = vol.boundsMin;
        hi = vol.boundsMax;
    } else {
        if (!p.has({"resolution"}) || !p.has({"values"}))
            p.fail("expected a density grid: \"filename\" (a .vol file), or \"resolution\" [nx, ny, nz] and \"values\"");
        const json &r = *p.find({"resolution"});
        JsonPath rAt = p.pathOf(p.keyOf({"resolution"}));
        if (!r.is_array() || r.size() != 3) p.failAt(rAt, "expected [nx, ny, nz], got " + describeJson(r));
        for (size_t a = 0; a < 3; ++a) {
            if (!r[a].is_number_integer() || r[a].get<long long>() < 1 || r[a].get<long long>() > 4096)
                p.failAt(rAt, "expected three whole numbers from 1 to 4096, got " + describeJson(r[a]));
            res[a] = r[a].get<int>();
        }
        const json &v = *p.find({"values"});
        JsonPath vAt = p.pathOf(p.keyOf({"values"}));
        size_t n = size_t(res[0]) * size_t(res[1]) * size_t(res[2]);
        if (!v.is_array() || v.size() != n)
            p.failAt(vAt, "expected " + std::to_string(n) + " numbers (nx * ny * nz, x fastest), got " + describeJson(v));
        values.reserve(n);
        for (const json &e : v) {
            if (!e.is_number()) p.failAt(vAt, "expected numbers, got " + describeJson(e));
            values.push_back(e.get<float>());
        }
    }
    for (float v : values)
        if (!(v >= 0 && std::isfinite(v)))
            p.fail("expected finite densities >= 0 in the grid, found " + std::to_string(v), {"filename", "values"});
    if (const json *b = p.find({"bounds"})) {
        JsonPath at = p.pathOf(p.keyOf({"bounds"}));
        if (!b->is_array() || b->size() != 2) p.failAt(at, "expected [[x0, y0, z0], [x1, y1, z1]], got " + describeJson(*b));
        lo = p.toVec3((*b)[0], at);
        hi = p.toVec3((*b)[1], at);
    }
    for (int a = 0; a < 3; ++a) {
        float size = std::max({1.0f, std::abs(lo[a]), std::abs(hi[a])});
        if (!(hi[a] - lo[a] > 1e-6f * size) || !std::isfinite(lo[a]) || !std::isfinite(hi[a]))
            p.fail("expected a box with its second corner above the first on every axis (by at least 1e-6 of its size)",
                   {"bounds", "filename"});
    }
    Transform box = Transform::translate(lo) * Transform::scale(hi - lo);
    Transform toWorld = p.getTransform({"transform", "to_world"}) * box;
    auto grid = std::make_shared<const DensityGrid>(res[0], res[1], res[2], std::move(values));
    return std::make_shared<Medium>(sigmaA, sigmaS, readPhaseG(p), std::move(grid), toWorld);
}

}  // namespace musa
