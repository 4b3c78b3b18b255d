// Stanford PLY reading: ASCII, binary little-endian and binary big-endian files (format
// 1.0). The `vertex` element gives positions (x y z) and, when present, normals (nx ny nz),
// texture coordinates (u v, s t, texture_u texture_v or texture_s texture_t) and colours
// (red green blue, or r g b; integers are divided by their type's maximum). The `face`
// element's list (vertex_indices or vertex_index) gives polygons, which are fanned into
// triangles (so a quad v0 v1 v2 v3 is v0 v1 v2 and v0 v2 v3, as Mitsuba 3 splits it).
// Other elements and properties are read past. Coordinates are kept as written: v points
// up the texture, as in OBJ files.
//
// Every count is checked against what the rest of the file can hold before anything is
// allocated, so a header that lies gets an error, not a huge allocation; errors name the
// header's line, or the element, item and byte offset of the body where reading failed.
#pragma once
#include <string>
#include <string_view>
#include <vector>
#include "core/color.h"
#include "shapes/triangle_mesh.h"

namespace musa {

struct PlyData {
    MeshData mesh;  ///< with the vertex colours, if any, in mesh.colors
    size_t polygons = 0;         ///< faces of the file (each fans into size - 2 triangles)
    std::vector<std::string> warnings;
};

/// Reads a PLY file. Throws std::runtime_error (the message does not repeat the path).
PlyData loadPly(const std::string &path);
/// Parses the bytes of a PLY file.
PlyData parsePly(std::string_view bytes);

}  // namespace musa
