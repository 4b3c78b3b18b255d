// The material of a pure medium boundary: invisible, it only switches the medium.
#include "materials/factories.h"

namespace musa {

namespace {
class InterfaceMaterial final : public Material {
public:
    bool sample(const SurfaceHit &, const Vec3f &, Vec2f, float, BSDFSample &) const override { return false; }
    Color3 eval(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return Color3(0); }
    float pdf(const SurfaceHit &, const Vec3f &, const Vec3f &) const override { return 0; }
    bool isInterface() const override { return true; }
    bool twoSided() const override { return false; }
};
}  // namespace

MaterialPtr interfaceMaterial() {
    static const MaterialPtr m = std::make_shared<InterfaceMaterial>();
    return m;
}

}  // namespace musa
