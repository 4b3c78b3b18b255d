#include "shapes/obj_loader.h"
#include <tiny_obj_loader.h>
#include <filesystem>
#include <map>
#include <sstream>
#include <tuple>

namespace musa {

ObjData loadObj(const std::string &path) {
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    cfg.vertex_color = false;
    std::filesystem::path dir = std::filesystem::path(path).parent_path();
    cfg.mtl_search_path = dir.string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, cfg)) {
        std::string err = reader.Error();
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        throw std::runtime_error(err.empty() ? "cannot parse OBJ file" : err);
    }
    ObjData out;
    std::istringstream ws(reader.Warning());
    for (std::string line; std::getline(ws, line);)
        if (!line.empty()) out.warnings.push_back(line);

    const auto &a = reader.GetAttrib();
    for (const auto &m : reader.GetMaterials()) {
        ObjMaterial om;
        om.name = m.name;
        om.kd = Color3(float(m.diffuse[0]), float(m.diffuse[1]), float(m.diffuse[2]));
        if (!m.diffuse_texname.empty()) om.mapKd = (dir / m.diffuse_texname).lexically_normal().string();
        out.materials.push_back(om);
    }

    // Do every corner's normal and UV exist? Use them only if all do.
    bool allN = !a.normals.empty(), allT = !a.texcoords.empty();
    for (const auto &s : reader.GetShapes())
        for (const auto &idx : s.mesh.indices) {
            if (idx.normal_index < 0) allN = false;
            if (idx.texcoord_index < 0) allT = false;
        }

    std::map<std::tuple<int, int, int>, uint32_t> remap;
    MeshData &md = out.mesh;
    for (const auto &s : reader.GetShapes()) {
        const auto &mesh = s.mesh;
        size_t offset = 0;
        for (size_t f = 0; f < mesh.num_face_vertices.size(); ++f) {
            size_t fv = mesh.num_face_vertices[f];
            if (fv != 3) {
                offset += fv;
                continue;
            }
            for (size_t k = 0; k < 3; ++k) {
                const auto &idx = mesh.indices[offset + k];
                if (idx.vertex_index < 0 || size_t(3 * idx.vertex_index + 2) >= a.vertices.size())
                    throw std::runtime_error("face refers to a vertex that does not exist");
                auto key = std::make_tuple(idx.vertex_index, allN ? idx.normal_index : -1,
                                           allT ? idx.texcoord_index : -1);
                auto it = remap.find(key);
                uint32_t vi;
                if (it != remap.end()) {
                    vi = it->second;
                } else {
                    vi = uint32_t(md.positions.size());
                    remap.emplace(key, vi);
                    const float *p = &a.vertices[3 * size_t(idx.vertex_index)];
                    md.positions.emplace_back(p[0], p[1], p[2]);
                    if (allN) {
                        if (size_t(3 * idx.normal_index + 2) >= a.normals.size())
                            throw std::runtime_error("face refers to a normal that does not exist");
                        const float *n = &a.normals[3 * size_t(idx.normal_index)];
                        md.normals.emplace_back(n[0], n[1], n[2]);
                    }
                    if (allT) {
                        if (size_t(2 * idx.texcoord_index + 1) >= a.texcoords.size())
                            throw std::runtime_error("face refers to a texture coordinate that does not exist");
                        const float *t = &a.texcoords[2 * size_t(idx.texcoord_index)];
                        md.uvs.emplace_back(t[0], t[1]);
                    }
                }
                md.indices.push_back(vi);
            }
            int mid = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
            out.faceMaterial.push_back(mid >= 0 && size_t(mid) < out.materials.size() ? uint32_t(mid) : kNoObjMaterial);
            offset += fv;
        }
    }
    if (md.indices.empty()) throw std::runtime_error("OBJ file has no faces");
    return out;
}

}  // namespace musa
