// glTF 2.0 scenes (.gltf and .glb), parsed by tinygltf (Debian's libtinygltf-dev; its
// implementation is compiled in loader/tiny_gltf.cpp) and read two ways: as the "gltf"
// surface of a darts scene, and as a scene of their own (`musa render model.glb`), which
// is the darts scene gltfSceneJson writes around that surface. docs/gltf.md lists what is
// read and how each glTF convention maps onto musa's.
//
// Every count, offset and index of the file is checked before it is used; errors are one
// line naming the glTF file, the line and column (of a .gltf file, or of a .glb file's
// JSON chunk) and the JSON path at fault. Files the glTF file refers to must lie inside its
// folder: absolute URIs, URIs with a scheme and paths that climb out of the folder are
// refused. Data URIs are decoded (their size is bounded by the file's).
#pragma once
#include <string>
#include <nlohmann/json.hpp>
#include "loader/surfaces.h"

namespace musa {

class SceneBuilder;
struct SceneSource;

/// The "gltf" surface: the meshes of the file's scene (`scene`, default the file's default
/// scene), placed by their nodes and then by `xf`, with the file's materials mapped onto
/// `principled` (or `mat`, when the surface names one), and its KHR_lights_punctual lights.
void loadGltfSurface(const Props &p, SceneBuilder &ctx, const Transform &xf, MaterialPtr mat, SurfaceOutput &out);

/// The darts scene that renders the glTF file `filename` (its bytes) by itself: the file's
/// first camera, or one framing the scene's bounds; 64 samples of path_tracer_mis; and a
/// uniform white environment when the file has no lights and no emissive materials.
nlohmann::json gltfSceneJson(const std::string &bytes, const std::string &filename, SceneSource &src);

}  // namespace musa
