// Wavefront OBJ reading (tinyobjloader): positions, normals, UVs, usemtl groups and
// the .mtl diffuse colour and texture of each material.
#pragma once
#include <filesystem>
#include <stdexcept>
#include <string>
#include "shapes/triangle_mesh.h"

namespace musa {

struct ObjMaterial {
    std::string name;
    Color3 kd{0.8f};
    std::string mapKd;  ///< resolved path of map_Kd, or ""
};

struct ObjData {
    MeshData mesh;
    std::vector<uint32_t> faceMaterial;  ///< index into materials per triangle (or ~0u); empty if no usemtl names one
    std::vector<ObjMaterial> materials;
    std::vector<std::string> warnings;
    std::vector<std::string> libraries;  ///< the material libraries read (paths)
};

/// Reads an OBJ file; polygons are triangulated. Throws std::runtime_error on failure.
ObjData loadObj(const std::string &path);
/// Parses OBJ text; `dir` is where its mtllib files and textures are looked up.
ObjData parseObj(std::string text, const std::filesystem::path &dir);

constexpr uint32_t kNoObjMaterial = ~0u;

}  // namespace musa
