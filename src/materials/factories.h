// Factories of the built-in materials (listed in materials/registry.cpp).
#pragma once
#include <optional>
#include "materials/material.h"
#include "materials/microfacet.h"
#include "params/props.h"

namespace musa {

class LoadContext;
class Texture;

/// The invisible material of bare medium boundaries (a pass-through surface).
MaterialPtr interfaceMaterial();

/// A lambertian with the given albedo texture.
MaterialPtr makeLambertian(std::shared_ptr<const Texture> albedo);

MaterialPtr createLambertian(const Props &p, LoadContext &ctx);
MaterialPtr createMetal(const Props &p, LoadContext &ctx);
MaterialPtr createDielectric(const Props &p, LoadContext &ctx);
MaterialPtr createDiffuseLight(const Props &p, LoadContext &ctx);
MaterialPtr createDirectionalLight(const Props &p, LoadContext &ctx);
MaterialPtr createPhong(const Props &p, LoadContext &ctx);
MaterialPtr createBlinnPhong(const Props &p, LoadContext &ctx);
MaterialPtr createBlend(const Props &p, LoadContext &ctx);
MaterialPtr createFresnelBlend(const Props &p, LoadContext &ctx);
MaterialPtr createNormalMapMaterial(const Props &p, LoadContext &ctx);
MaterialPtr createBumpMapMaterial(const Props &p, LoadContext &ctx);
MaterialPtr createRoughConductor(const Props &p, LoadContext &ctx);
MaterialPtr createConductor(const Props &p, LoadContext &ctx);
MaterialPtr createThinDielectric(const Props &p, LoadContext &ctx);
MaterialPtr createTwoSided(const Props &p, LoadContext &ctx);
MaterialPtr createRoughPlastic(const Props &p, LoadContext &ctx);
MaterialPtr createPlastic(const Props &p, LoadContext &ctx);
MaterialPtr createRoughDielectric(const Props &p, LoadContext &ctx);
MaterialPtr createPrincipled(const Props &p, LoadContext &ctx);
MaterialPtr createAdd(const Props &p, LoadContext &ctx);
MaterialPtr createTransparent(const Props &p, LoadContext &ctx);
MaterialPtr createDiffuseTransmission(const Props &p, LoadContext &ctx);
MaterialPtr createTranslucent(const Props &p, LoadContext &ctx);

/// What a dielectric multiplies its reflected and its transmitted light by: `albedo` (or
/// `tint`) for both, or `reflectance` and `transmittance` (Mitsuba's `specular_...`, darts'
/// exporter's names) apart; 1 by default.
struct DielectricTints {
    std::shared_ptr<const Texture> reflect, transmit;
};
DielectricTints readDielectricTints(const Props &p, LoadContext &ctx);

/// The relative index of refraction (inside over outside) of a dielectric: `ior`, or
/// Mitsuba 3's `int_ior` / `ext_ior` (outside: air, 1.000277), each a positive number or a
/// material's name ("bk7", "water", "polypropylene", ...); `def` when none is given.
float readIor(const Props &p, float def);

/// A microfacet material's roughness: a texture read as `roughness` r, whose alpha is r^2
/// (Blender's and darts' parameter), or as `alpha` itself (Mitsuba's and pbrt's); and its
/// distribution.
struct Roughness {
    std::shared_ptr<const Texture> texture;
    bool isAlpha = false;
    MicrofacetKind kind = MicrofacetKind::GGX;
    Masking masking = Masking::HeightCorrelated;
    /// The alpha at a hit (the texture's value clamped to [0, 1]), at least 1e-3.
    float alpha(const SurfaceHit &h) const;
};
/// `alpha` or `roughness` (default roughness 0.3), and `distribution`: `ggx` (the default;
/// also `trowbridge_reitz`) or `beckmann`; Blender's `multi_ggx` and others are read as ggx
/// with a warning; `masking`: `height_correlated` (the default) or `separable` (Mitsuba 3's).
Roughness readRoughness(const Props &p, LoadContext &ctx);
/// `masking` alone (principled reads it too).
Masking readMasking(const Props &p);

/// The roughness of a microfacet lobe that may be anisotropic (rough_conductor,
/// rough_dielectric): `u` along the tangent dp/du, and either Mitsuba 3's own alpha `v`
/// along the bitangent, or Blender's `anisotropy` in [-1, 1], which stretches an isotropic
/// alpha along the tangent (> 0) or the bitangent (< 0); the lobe's frame is the shading
/// frame turned about the normal by `rotation` (in turns, Blender's).
struct AnisotropicRoughness {
    Roughness u;
    std::optional<Roughness> v;
    float anisotropy = 0;
    float rotCos = 1, rotSin = 0;
    /// The distribution at a hit (regularized where the hit asks for it).
    Microfacet at(const SurfaceHit &h) const;
    /// A shading-frame direction in the lobe's frame, and back.
    Vec3f toLobe(const Vec3f &d) const { return {rotCos * d.x + rotSin * d.y, -rotSin * d.x + rotCos * d.y, d.z}; }
    Vec3f fromLobe(const Vec3f &d) const { return {rotCos * d.x - rotSin * d.y, rotSin * d.x + rotCos * d.y, d.z}; }
};
/// readRoughness(), or Mitsuba 3's `alpha_u` and `alpha_v` (textures, 0.1 each; not with
/// `alpha`, `roughness` or `anisotropy`), with `anisotropy` (0) and `rotation` (0).
AnisotropicRoughness readAnisotropicRoughness(const Props &p, LoadContext &ctx);

/// Wraps `nested` with a normal map read from `normalsKey` (+ "strength", "flip_green").
MaterialPtr makeNormalMapped(MaterialPtr nested, const Props &p, LoadContext &ctx, Keys normalsKey);
/// Wraps `nested` with a bump map read from `heightKey` (+ "bump_scale", "distance", "invert").
MaterialPtr makeBumpMapped(MaterialPtr nested, const Props &p, LoadContext &ctx, Keys heightKey);

}  // namespace musa
