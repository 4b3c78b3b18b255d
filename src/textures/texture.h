// Textures: colours that vary over a surface (by UV) or through space (by position).
#pragma once
#include <memory>
#include "core/interaction.h"
#include "core/transform.h"

namespace musa {

class Texture {
public:
    virtual ~Texture() = default;
    /// Linear RGB value at a hit.
    virtual Color3 eval(const SurfaceHit &hit) const = 0;
    /// Scalar value: the luminance of eval().
    float evalScalar(const SurfaceHit &hit) const { return eval(hit).luminance(); }
    /// Non-null when the texture is the same everywhere.
    virtual const Color3 *constantValue() const { return nullptr; }
    /// A representative (average) value, e.g. for estimating a light's power.
    virtual Color3 average() const = 0;

    /// Placement: the texture's own space is mapped into the scene by this transform,
    /// so lookups use its inverse (a scale of 2 makes the pattern twice as large).
    void setPlacement(const Transform &toScene) { toTexture_ = toScene.inverse(); placed_ = !toScene.isIdentity(); }

protected:
    Vec3f solidPoint(const SurfaceHit &h) const { return placed_ ? toTexture_.point(h.p) : h.p; }
    Vec2f uvPoint(const SurfaceHit &h) const {
        if (!placed_) return h.uv;
        Vec3f q = toTexture_.point(Vec3f(h.uv.x, h.uv.y, 0));
        return {q.x, q.y};
    }

private:
    Transform toTexture_;
    bool placed_ = false;
};

using TexturePtr = std::shared_ptr<const Texture>;
/// A texture while its factory builds it (its placement still to be set).
using TextureBuildPtr = std::shared_ptr<Texture>;

}  // namespace musa
