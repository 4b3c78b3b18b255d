// Normal and bump mapping: wrappers that change a hit's shading normal, then shade it
// with the nested material.
//   normal map: n = 2 rgb - 1 in the tangent frame (T along dp/du, B along dp/dv, N the
//               shading normal; OpenGL convention, +green = +v; flip_green for DirectX);
//               x and y scaled by `strength`.
//   bump map:   pbrt's BumpMap: the height's finite differences along u and v displace
//               dp/du and dp/dv along the normal; n = dp/du' x dp/dv'.
// Directions on the wrong side of the geometric surface are dropped by the integrator,
// so perturbed normals cannot leak light or create energy.
#include "materials/factories.h"
#include "params/load_context.h"
#include "textures/texture.h"

namespace musa {

namespace {

class Wrapper : public MaterialWrapper {
public:
    using MaterialWrapper::MaterialWrapper;

protected:
    /// Sets the shading normal (kept on the side of ng) and rebuilds the frame.
    static void setNormal(SurfaceHit &h, Vec3f n) {
        float l = length(n);
        if (!(l > 0) || !std::isfinite(l)) return;
        n = n / l;
        if (dot(n, h.ns) < 0) n = -n;
        h.ns = n;
        h.shading = Frame(n, h.dpdu);
    }
};

class NormalMap final : public Wrapper {
public:
    NormalMap(MaterialPtr nested, TexturePtr normals, float strength, bool flipGreen)
        : Wrapper(nested), normals_(normals), strength_(strength), flipGreen_(flipGreen) {}
    void adjustShading(SurfaceHit &h) const override {
        nested_->adjustShading(h);
        Color3 c = normals_->eval(h);
        float x = (2 * c.r - 1) * strength_, y = (2 * c.g - 1) * strength_ * (flipGreen_ ? -1 : 1), z = 2 * c.b - 1;
        if (x == 0 && y == 0) return;  // a flat map changes nothing
        Vec3f n = h.ns;
        Vec3f t = h.dpdu - n * dot(n, h.dpdu);
        if (!(lengthSquared(t) > 0)) return;
        t = normalize(t);
        // B follows dp/dv (handedness from the parameterisation).
        Vec3f b = cross(n, t);
        if (dot(b, h.dpdv) < 0) b = -b;
        setNormal(h, t * x + b * y + n * std::max(z, 1e-3f));
    }

private:
    TexturePtr normals_;
    float strength_;
    bool flipGreen_;
};

class BumpMap final : public Wrapper {
public:
    BumpMap(MaterialPtr nested, TexturePtr height, float scale, float delta)
        : Wrapper(nested), height_(height), scale_(scale), delta_(delta) {}
    void adjustShading(SurfaceHit &h) const override {
        nested_->adjustShading(h);
        float d0 = height_->evalScalar(h);
        SurfaceHit hu = h, hv = h;
        hu.uv.x += delta_;
        hu.p += h.dpdu * delta_;
        hv.uv.y += delta_;
        hv.p += h.dpdv * delta_;
        float dddu = (height_->evalScalar(hu) - d0) / delta_ * scale_;
        float dddv = (height_->evalScalar(hv) - d0) / delta_ * scale_;
        if (dddu == 0 && dddv == 0) return;  // a constant height changes nothing
        Vec3f n = h.ns;
        Vec3f dpdu = h.dpdu + n * dddu, dpdv = h.dpdv + n * dddv;
        setNormal(h, cross(dpdu, dpdv));
    }

private:
    TexturePtr height_;
    float scale_, delta_;
};

/// A normals texture is tangent-space data: image files are read without sRGB decoding.
TexturePtr readNormals(const Props &p, LoadContext &ctx, Keys keys) {
    const json *v = p.find(keys);
    if (!v) p.fail(std::string("missing required \"") + *keys.begin() + "\" (a normal map texture)");
    JsonPath at = p.pathOf(p.keyOf(keys));
    if (v->is_string()) {
        json img = {{"type", "image"}, {"filename", *v}, {"raw", true}};
        return ctx.textureAt(p, img, at);
    }
    if (v->is_object() && v->contains("type") && (*v)["type"] == "image" && !v->contains("raw")) {
        json img = *v;
        img["raw"] = true;
        return ctx.textureAt(p, img, at);
    }
    return ctx.textureAt(p, *v, at);
}

}  // namespace

MaterialPtr makeNormalMapped(MaterialPtr nested, const Props &p, LoadContext &ctx, Keys normalsKey) {
    TexturePtr n = readNormals(p, ctx, normalsKey);
    float strength = p.getPositive({"strength", "normal_strength"}, 1, true);
    return std::make_shared<NormalMap>(nested, n, strength, p.getBool({"flip_green"}, false));
}

MaterialPtr makeBumpMapped(MaterialPtr nested, const Props &p, LoadContext &ctx, Keys heightKey) {
    TexturePtr h = ctx.texture(p, heightKey, Color3(0));
    float scale = p.getFloat({"bump_scale", "scale", "strength"}, 1);
    if (p.getBool({"invert"}, false)) scale = -scale;
    float delta = p.getPositive({"distance", "delta"}, 5e-4f);
    return std::make_shared<BumpMap>(nested, h, scale, delta);
}

// {"type": "normal map", "normals": <texture>, "strength": s, "nested": <material>}
MaterialPtr createNormalMapMaterial(const Props &p, LoadContext &ctx) {
    MaterialPtr nested = ctx.material(p, {"nested", "material"}, nullptr);
    if (!nested) p.fail("missing required \"nested\" (a material)");
    return makeNormalMapped(nested, p, ctx, {"normals", "normal_map", "texture"});
}

// {"type": "bump map", "height": <texture>, "strength": s, "distance": d, "invert": b, "nested": <material>}
MaterialPtr createBumpMapMaterial(const Props &p, LoadContext &ctx) {
    MaterialPtr nested = ctx.material(p, {"nested", "material"}, nullptr);
    if (!nested) p.fail("missing required \"nested\" (a material)");
    if (!p.has({"height", "bump_map", "texture"})) p.fail("missing required \"height\" (a texture)");
    return makeBumpMapped(nested, p, ctx, {"height", "bump_map", "texture"});
}

}  // namespace musa
