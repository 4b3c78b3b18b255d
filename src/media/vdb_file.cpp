// Reading density grids from OpenVDB files.
#include <openvdb/openvdb.h>
#include <mutex>
#include <stdexcept>
#include "media/density_grid.h"

namespace musa {

namespace {

/// Fills `vol` with the grid's values over its active voxels' bounding box (x fastest) and
/// returns that box; errors if it is empty or too large once dense.
template <class GridT>
openvdb::CoordBBox densify(const GridT &grid, VolFile &vol) {
    openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
    if (box.empty()) throw std::runtime_error("grid \"" + grid.getName() + "\" has no active voxels");
    size_t count = 1;
    for (int a = 0; a < 3; ++a) {
        int n = box.dim()[a];
        if (n > 4096) throw std::runtime_error("active voxels span " + std::to_string(n) + " voxels on one axis (expected at most 4096)");
        vol.resolution[size_t(a)] = n;
        count *= size_t(n);
    }
    if (count > (size_t(1) << 30))
        throw std::runtime_error("active voxels span " + std::to_string(count) + " voxels (expected at most 2^30 once made dense)");
    vol.values.resize(count);
    auto acc = grid.getConstAccessor();
    size_t i = 0;
    for (int z = box.min().z(); z <= box.max().z(); ++z)
        for (int y = box.min().y(); y <= box.max().y(); ++y)
            for (int x = box.min().x(); x <= box.max().x(); ++x) vol.values[i++] = float(acc.getValue(openvdb::Coord(x, y, z)));
    return box;
}

}  // namespace

VolFile readVdbFile(const std::filesystem::path &path, const std::string &name) {
    static std::once_flag initialised;
    std::call_once(initialised, [] { openvdb::initialize(); });
    openvdb::GridBase::Ptr base;
    std::vector<std::string> floatGrids, allGrids;
    try {
        openvdb::io::File file(path.string());
        file.open(false);  // (no delayed loading: the file is read now, then closed)
        for (auto it = file.beginName(); it != file.endName(); ++it) allGrids.push_back(it.gridName());
        openvdb::GridPtrVecPtr meta = file.readAllGridMetadata();
        for (const auto &g : *meta)
            if (g->isType<openvdb::FloatGrid>() || g->isType<openvdb::DoubleGrid>()) floatGrids.push_back(g->getName());
        std::string pick = name;
        if (pick.empty() && file.hasGrid("density")) pick = "density";  // (Blender's smoke)
        if (pick.empty()) {
            if (floatGrids.size() != 1) {
                std::string list;
                for (const auto &n : floatGrids) list += (list.empty() ? "" : ", ") + n;
                throw std::runtime_error(floatGrids.empty() ? "no float grid in the file"
                                                            : "several float grids (" + list + "); name one with \"grid\"");
            }
            pick = floatGrids[0];
        }
        if (!file.hasGrid(pick)) {
            std::string list;
            for (const auto &n : allGrids) list += (list.empty() ? "" : ", ") + n;
            throw std::runtime_error("no grid called \"" + pick + "\" (the file has " + (list.empty() ? "none" : list) + ")");
        }
        base = file.readGrid(pick);
        file.close();
    } catch (const openvdb::Exception &e) {
        throw std::runtime_error(e.what());
    }
    const openvdb::math::Transform &xf = base->transform();
    bool diagonal = xf.isLinear();
    if (diagonal) {
        openvdb::Mat4d m = xf.baseMap()->getAffineMap()->getMat4();
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) diagonal = diagonal && (r == c || m(r, c) == 0);
    }
    if (!diagonal)
        throw std::runtime_error("grid \"" + base->getName() + "\" has voxels that are not axis-aligned boxes (" +
                                 xf.baseMap()->type() + "); expected scale and translation only");
    VolFile vol;
    openvdb::CoordBBox box;
    if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(base)) box = densify(*f, vol);
    else if (auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(base)) box = densify(*d, vol);
    else throw std::runtime_error("grid \"" + base->getName() + "\" holds " + base->valueType() + " values (expected float)");
    // Voxel (i, j, k) is centred on index-space point (i, j, k): the cells fill
    // [min - 0.5, max + 0.5] in index space.
    openvdb::Vec3d lo = xf.indexToWorld(box.min().asVec3d() - openvdb::Vec3d(0.5));
    openvdb::Vec3d hi = xf.indexToWorld(box.max().asVec3d() + openvdb::Vec3d(0.5));
    for (int a = 0; a < 3; ++a) {
        if (!(lo[a] < hi[a]))
            throw std::runtime_error("grid \"" + base->getName() + "\" has a mirrored axis (negative voxel size); expected positive scales");
        vol.boundsMin[a] = float(lo[a]);
        vol.boundsMax[a] = float(hi[a]);
    }
    return vol;
}

}  // namespace musa
