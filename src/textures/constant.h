#pragma once
#include "textures/texture.h"

namespace musa {

/// The same colour everywhere. JSON: {"type": "constant", "color": [r,g,b]}.
class ConstantTexture final : public Texture {
public:
    explicit ConstantTexture(Color3 c) : c_(c) {}
    Color3 eval(const SurfaceHit &) const override { return c_; }
    const Color3 *constantValue() const override { return &c_; }
    Color3 average() const override { return c_; }

private:
    Color3 c_;
};

}  // namespace musa
