#include "shapes/obj_loader.h"
#include "core/resources.h"
#include <tiny_obj_loader.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <map>
#include <sstream>
#include <tuple>

namespace musa {

namespace {


/// The material library text for an OBJ: its mtllib files, plus an empty entry for every
/// `usemtl` name they do not define, so that names survive (darts maps them to scene
/// materials even when no .mtl exists).
std::string materialText(const std::string &objText, const std::filesystem::path &dir,
                         std::vector<std::string> &warnings) {
    std::string mtl;
    std::set<std::string> defined, used;
    std::istringstream lines(objText);
    size_t lineNo = 0;
    for (std::string line; std::getline(lines, line);) {
        ++lineNo;
        std::istringstream ls(line);
        std::string key, rest;
        ls >> key;
        if (key == "v" || key == "vn" || key == "vt") {
            // tinyobjloader reads a malformed number as 0; refuse it instead.
            std::istringstream nums(line.substr(line.find(key) + key.size()));
            for (std::string tok; nums >> tok;) {
                char *end = nullptr;
                double d = std::strtod(tok.c_str(), &end);
                if (end != tok.c_str() + tok.size() || !std::isfinite(d))
                    throw std::runtime_error("line " + std::to_string(lineNo) + ": \"" + tok +
                                             "\" is not a finite number (" + key + ")");
            }
            continue;
        }
        std::getline(ls >> std::ws, rest);
        while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ')) rest.pop_back();
        if (key == "mtllib" && !rest.empty()) {
            std::filesystem::path f = dir / rest;
            std::error_code ec;
            if (!std::filesystem::exists(f, ec)) {
                warnings.push_back("material library " + rest + " not found");
            } else {
                try {
                    mtl += readFileBytes(f.string(), uint64_t(1) << 28) + "\n";
                } catch (const std::exception &e) {
                    throw std::runtime_error("material library " + rest + ": " + e.what());
                }
            }
        } else if (key == "usemtl" && !rest.empty()) {
            used.insert(rest);
        }
    }
    std::istringstream ml(mtl);
    for (std::string line; std::getline(ml, line);) {
        std::istringstream ls(line);
        std::string key, name;
        ls >> key >> name;
        if (key == "newmtl") defined.insert(name);
    }
    for (const auto &u : used)
        if (!defined.count(u)) mtl += "\nnewmtl " + u + "\nKd 0.8 0.8 0.8\n";
    return mtl;
}

}  // namespace

ObjData loadObj(const std::string &path) {
    std::string text = readFileBytes(path);
    // Parsed, an OBJ takes a few times its text size (vertex arrays, index remapping).
    checkMemory(uint64_t(text.size()) * 8, "an OBJ file of " + formatBytes(text.size()));
    return parseObj(std::move(text), std::filesystem::path(path).parent_path());
}

ObjData parseObj(std::string objText, const std::filesystem::path &dir) {
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    cfg.vertex_color = false;
    cfg.mtl_search_path = dir.string();
    std::vector<std::string> preWarnings;
    std::string mtlText = materialText(objText, dir, preWarnings);
    // All libraries are now in mtlText: read it through one mtllib line (a commented-out
    // original keeps the line count).
    std::string text = "mtllib musa.mtl\n";
    text.reserve(objText.size() + 64);
    std::istringstream lines(objText);
    for (std::string line; std::getline(lines, line);) {
        size_t i = line.find_first_not_of(" \t");
        if (i != std::string::npos && line.compare(i, 6, "mtllib") == 0) text += "# ";
        text += line;
        text += '\n';
    }
    objText = std::move(text);
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(objText, mtlText, cfg)) {
        std::string err = reader.Error();
        while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
        throw std::runtime_error(err.empty() ? "cannot parse OBJ file" : err);
    }
    std::string().swap(objText);  // the text is no longer needed: free it before building the mesh
    ObjData out;
    out.warnings = preWarnings;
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

    // Corners sharing (vertex, normal, uv) become one vertex. With positions only (no
    // normals or UVs used), a flat table per OBJ vertex does it in 4 bytes per vertex.
    std::map<std::tuple<int, int, int>, uint32_t> remap;
    const bool flat = !allN && !allT;
    std::vector<uint32_t> flatRemap(flat ? a.vertices.size() / 3 : 0, ~0u);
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
                if (idx.vertex_index < 0 || 3 * size_t(idx.vertex_index) + 2 >= a.vertices.size())
                    throw std::runtime_error("face refers to a vertex that does not exist");
                auto key = std::make_tuple(idx.vertex_index, allN ? idx.normal_index : -1,
                                           allT ? idx.texcoord_index : -1);
                uint32_t vi = flat ? flatRemap[size_t(idx.vertex_index)] : ~0u;
                if (!flat) {
                    auto it = remap.find(key);
                    if (it != remap.end()) vi = it->second;
                }
                if (vi == ~0u) {
                    vi = uint32_t(md.positions.size());
                    if (flat) flatRemap[size_t(idx.vertex_index)] = vi;
                    else remap.emplace(key, vi);
                    const float *p = &a.vertices[3 * size_t(idx.vertex_index)];
                    md.positions.emplace_back(p[0], p[1], p[2]);
                    if (allN) {
                        if (idx.normal_index < 0 || 3 * size_t(idx.normal_index) + 2 >= a.normals.size())
                            throw std::runtime_error("face refers to a normal that does not exist");
                        const float *n = &a.normals[3 * size_t(idx.normal_index)];
                        md.normals.emplace_back(n[0], n[1], n[2]);
                    }
                    if (allT) {
                        if (idx.texcoord_index < 0 || 2 * size_t(idx.texcoord_index) + 1 >= a.texcoords.size())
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
