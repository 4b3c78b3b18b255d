// The colours a mesh gives at its vertices (a PLY file's `red green blue`), interpolated
// over each triangle: what Mitsuba 3's `mesh_attribute` texture gives for `vertex_color`.
// On a surface without vertex colours (a sphere, an OBJ mesh) the texture is its `default`,
// black unless given, so that a material meant for coloured meshes shows where it is not on
// one. JSON: {"type": "vertex_color", "default": [r, g, b]}.
#include "core/vertex_attributes.h"
#include "params/load_context.h"
#include "textures/factories.h"

namespace musa {

namespace {
class VertexColorTexture final : public Texture {
public:
    explicit VertexColorTexture(Color3 fallback) : fallback_(fallback) {}
    Color3 eval(const SurfaceHit &h) const override { return h.attributes ? h.attributes->vertexColor(h) : fallback_; }
    /// Unknown before a surface is hit: a mid grey stands in (for estimates such as a
    /// textured emitter's power).
    Color3 average() const override { return Color3(0.5f); }

private:
    Color3 fallback_;
};
}  // namespace

TextureBuildPtr createVertexColorTexture(const Props &p, LoadContext &) {
    return std::make_shared<VertexColorTexture>(p.getColor({"default"}, Color3(0)));
}

}  // namespace musa
