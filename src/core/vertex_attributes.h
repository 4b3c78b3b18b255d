// Values a surface defines at its vertices and interpolates over its primitives (a PLY
// mesh's colours). A hit points to its surface's attributes (SurfaceHit::attributes), so
// that a texture can read them without knowing shapes, which sit above textures.
#pragma once
#include "core/color.h"

namespace musa {

struct SurfaceHit;

class VertexAttributes {
public:
    virtual ~VertexAttributes() = default;
    /// The vertex colours of the hit's primitive, interpolated at its point.
    virtual Color3 vertexColor(const SurfaceHit &h) const = 0;
};

}  // namespace musa
