#include "loader/surfaces.h"
#include "core/rng.h"
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include "core/image.h"
#include "loader/gltf.h"
#include "loader/scene_builder.h"
#include "params/names.h"
#include "lights/registry.h"
#include "shapes/instanced_mesh.h"
#include "shapes/obj_loader.h"
#include "shapes/ply_loader.h"
#include "shapes/triangle_mesh.h"
#include "lights/factories.h"
#include "materials/factories.h"
#include "media/factories.h"
#include "textures/constant.h"
#include "textures/factories.h"

namespace musa {

namespace {


MaterialPtr requireMaterial(const Props &p, MaterialPtr m, SceneBuilder &ctx) {
    if (m) return m;
    p.warn("no \"material\"; using a grey lambertian (albedo 0.8)");
    return ctx.defaultMaterial;
}

void loadSphere(const Props &p, SceneBuilder &ctx, const Transform &xf, MaterialPtr mat, SurfaceOutput &out) {
    auto s = makeSphere(p.getPositive({"radius"}, 1), xf, ctx.embreeSpheres);
    s->setMaterial(requireMaterial(p, mat, ctx));
    out.shapes.push_back(s);
}

void loadQuad(const Props &p, SceneBuilder &ctx, const Transform &xf, MaterialPtr mat, SurfaceOutput &out) {
    Vec2f size = p.getVec2({"size"}, Vec2f(1, 1));
    if (!(size.x > 0 && size.y > 0)) p.fail("expected a positive size", {"size"});
    auto s = makeQuad(size, xf);
    s->setMaterial(requireMaterial(p, mat, ctx));
    out.shapes.push_back(s);
}

void loadDisk(const Props &p, SceneBuilder &ctx, const Transform &xf, MaterialPtr mat, SurfaceOutput &out) {
    auto s = makeDisk(p.getPositive({"radius"}, 1), xf);
    s->setMaterial(requireMaterial(p, mat, ctx));
    out.shapes.push_back(s);
}

std::vector<Vec3f> readPoints(const Props &p, Keys keys, size_t n) {
    const json *v = p.find(keys);
    JsonPath at = p.pathOf(p.keyOf(keys));
    if (!v->is_array() || v->size() != n)
        p.failAt(at, "expected an array of " + std::to_string(n) + " points, got " + describeJson(*v));
    std::vector<Vec3f> r;
    for (size_t i = 0; i < n; ++i) {
        JsonPath ai = at;
        ai.push_back(i);
        if (!(*v)[i].is_array()) p.failAt(ai, "expected an array of numbers, got " + describeJson((*v)[i]));
        r.push_back(p.toVec3((*v)[i], ai));
    }
    return r;
}

void loadTriangle(const Props &p, SceneBuilder &ctx, const Transform &xf, MaterialPtr mat, SurfaceOutput &out) {
    if (!p.has({"positions"})) p.fail("missing required \"positions\" (3 points)");
    MeshData d;
    d.positions = readPoints(p, {"positions"}, 3);
    if (p.has({"normals"})) d.normals = readPoints(p, {"normals"}, 3);
    if (p.has({"uvs"})) {
        const json *v = p.find({"uvs"});
        JsonPath at = p.pathOf(p.keyOf({"uvs"}));
        if (!v->is_array() || v->size() != 3) p.failAt(at, "expected 3 UV pairs, got " + describeJson(*v));
        for (size_t i = 0; i < 3; ++i) {
            JsonPath ai = at;
            ai.push_back(i);
            const json &e = (*v)[i];
            if (!e.is_array() || e.size() != 2) p.failAt(ai, "expected [u, v], got " + describeJson(e));
            d.uvs.emplace_back(p.toFloat(e[0], ai), p.toFloat(e[1], ai));
        }
    }
    d.indices = {0, 1, 2};
    auto mesh = std::make_shared<TriangleMesh>(std::move(d), xf);
    if (mesh->primitiveCount() == 0) p.fail("the triangle is degenerate (zero area)", {"positions"});
    mesh->setMaterial(requireMaterial(p, mat, ctx));
    out.shapes.push_back(mesh);
}

}  // namespace

/// The key of a mesh file read one way (its v turned or not): its path, marked when turned.
std::string meshKey(const std::string &resolved, bool flipV) { return flipV ? resolved + "#flip_v" : resolved; }

/// An OBJ file that several mesh surfaces use: read once, its mesh kept in object space.
struct SharedMesh {
    std::shared_ptr<const MeshPrototype> prototype;
    std::vector<uint32_t> faceMaterial;  // OBJ material per (kept) triangle, or empty
    std::vector<ObjMaterial> materials;
    std::map<uint32_t, MaterialPtr> fromMtl;  // the lambertians made from the .mtl, per OBJ material
};

void countMeshFiles(const Props &root, SceneBuilder &ctx) {
    std::function<void(const json &)> walk = [&](const json &v) {
        if (v.is_array()) {
            for (const json &e : v) walk(e);
        } else if (v.is_object()) {
            auto type = v.find("type"), file = v.find("filename"), flip = v.find("flip_v");
            if (type != v.end() && type->is_string() && canonicalName(type->get<std::string>()) == "mesh" &&
                file != v.end() && file->is_string())
                ++ctx.meshFileUses[meshKey(ctx.source->resolve(file->get<std::string>()).string(),
                                           flip != v.end() && *flip == true)];
            for (const auto &e : v.items()) walk(e.value());
        }
    };
    if (const json *surfaces = root.has({"surfaces"}) ? &root.raw().at(root.keyOf({"surfaces"})) : nullptr) walk(*surfaces);
}

namespace {

void loadMesh(const Props &p, SceneBuilder &ctx, const Transform &xf, MaterialPtr mat, SurfaceOutput &out) {
    std::string written = p.getString({"filename"});
    std::string resolved = ctx.source->resolve(written).string();
    if (!std::filesystem::exists(resolved))
        p.fail("file \"" + written + "\" not found (looked for " + resolved + ")", {"filename"});
    // A mesh file is OBJ, or PLY by its extension.
    const bool ply = fileExtension(resolved) == ".ply";
    const char *format = ply ? "PLY" : "OBJ";
    const bool flipV = p.getBool({"flip_v"}, false);
    const std::string key = meshKey(resolved, flipV);
    auto read = [&]() {
        ObjData obj;
        try {
            if (ply) {
                PlyData data = loadPly(resolved);
                obj.mesh = std::move(data.mesh);
                obj.warnings = std::move(data.warnings);
            } else {
                obj = loadObj(resolved);
            }
        } catch (const std::exception &e) {
            p.fail(std::string("cannot read ") + format + " \"" + written + "\" (" + resolved + "): " + e.what(), {"filename"});
        }
        if (flipV)
            for (Vec2f &uv : obj.mesh.uvs) uv.y = 1 - uv.y;
        for (const auto &w : obj.warnings) p.warn(std::string(format) + " " + written + ": " + w, {"filename"});
        for (const auto &f : obj.libraries) ctx.source->uses(f);
        return obj;
    };
    // The shape, the OBJ's materials, and its material per triangle.
    std::shared_ptr<Shape> mesh;
    std::vector<uint32_t> per;
    const std::vector<ObjMaterial> *objMaterials;
    std::map<uint32_t, MaterialPtr> ownMtl, *fromMtl = &ownMtl;
    ObjData obj;
    if (ctx.instancing && ctx.meshFileUses[key] > 1) {
        std::shared_ptr<SharedMesh> &shared = ctx.sharedMeshes[key];
        if (!shared) {
            obj = read();
            auto m = std::make_shared<SharedMesh>();
            m->faceMaterial = std::move(obj.faceMaterial);
            auto local = std::make_shared<TriangleMesh>(std::move(obj.mesh), Transform(), &m->faceMaterial);
            if (local->primitiveCount() == 0) p.fail("mesh \"" + written + "\" has only degenerate faces", {"filename"});
            m->prototype = std::make_shared<MeshPrototype>(std::move(local));
            m->materials = std::move(obj.materials);
            shared = std::move(m);
        }
        mesh = std::make_shared<InstancedMesh>(shared->prototype, xf);
        per = shared->faceMaterial;
        objMaterials = &shared->materials;
        fromMtl = &shared->fromMtl;  // (an image's texture is made once for all the copies)
    } else {
        obj = read();
        per = std::move(obj.faceMaterial);
        mesh = std::make_shared<TriangleMesh>(std::move(obj.mesh), xf, &per);
        if (mesh->primitiveCount() == 0) p.fail("mesh \"" + written + "\" has only degenerate faces", {"filename"});
        objMaterials = &obj.materials;
    }
    std::string prefix = p.getString({"material_prefix"}, "");
    bool explicitMat = p.has({"material"});

    // One scene material per OBJ material: prefix+name from "materials", else the
    // surface's own material, else a lambertian from the .mtl Kd / map_Kd.
    std::vector<MaterialPtr> list;
    std::map<uint32_t, uint32_t> slot;
    std::set<std::string> warned;
    auto materialFor = [&](uint32_t objMat) -> uint32_t {
        auto it = slot.find(objMat);
        if (it != slot.end()) return it->second;
        MaterialPtr m;
        if (objMat != kNoObjMaterial) {
            const ObjMaterial &om = (*objMaterials)[objMat];
            auto named = ctx.namedMaterials.find(prefix + om.name);
            if (named != ctx.namedMaterials.end()) {
                m = named->second;
            } else if (explicitMat && mat) {
                if (!prefix.empty() && warned.insert(om.name).second)
                    p.warn("no material \"" + prefix + om.name + "\" for usemtl \"" + om.name +
                               "\"; using \"material\"",
                           {"material_prefix"});
                m = mat;
            } else if (MaterialPtr &made = (*fromMtl)[objMat]) {
                m = made;
            } else {
                TexturePtr albedo = std::make_shared<ConstantTexture>(om.kd);
                if (!om.mapKd.empty()) {
                    try {
                        albedo = std::make_shared<ImageTexture>(ctx.imageFile(om.mapKd, false));
                    } catch (const std::exception &e) {
                        p.fail("OBJ " + written + ": material \"" + om.name + "\": map_Kd: " + e.what(), {"filename"});
                    }
                }
                m = made = makeLambertian(albedo);
            }
        } else {
            m = requireMaterial(p, mat, ctx);
        }
        uint32_t s = uint32_t(list.size());
        list.push_back(m);
        slot[objMat] = s;
        return s;
    };
    for (auto &f : per) f = materialFor(f);  // OBJ material, then scene material, per face
    if (per.empty()) materialFor(kNoObjMaterial);  // no usemtl: the one material for every face
    if (list.size() == 1) mesh->setMaterial(list[0]);
    else mesh->setMaterials(list, std::move(per));
    out.shapes.push_back(mesh);
}

// The spec's form of a medium: {"type": "constant_medium", "boundary": <surface>,
// "density": sigma_t, "phase_function": {"type": "isotropic_phase_function", "albedo": a}}.
// The boundary becomes an invisible interface with the medium inside.
void loadConstantMedium(const Props &p, SceneBuilder &ctx, const Transform &xf, MaterialPtr, SurfaceOutput &out) {
    if (!p.has({"boundary"})) p.fail("missing required \"boundary\" (a closed surface)");
    json mj = json::object();
    if (const json *d = p.find({"density", "total", "sigma_t"})) mj["total"] = *d;
    if (const json *ph = p.find({"phase_function", "phase", "material"})) mj["phase_function"] = *ph;
    if (const json *a = p.find({"albedo"})) mj["albedo"] = *a;
    Props mp(mj, p.sourcePtr(), p.path());
    MediumInterface mi;
    mi.inside = ctx.keepMedium(createHomogeneousMedium(mp), p);  // (kept with p: mp reads a local copy)
    mi.outside = ctx.haze;
    mi.set = true;
    size_t first = out.shapes.size();
    Props b = p.child({"boundary"});
    loadSurface(b, ctx, xf, interfaceMaterial(), out);
    // Inside is where the normals point away from. A boundary built from quads can easily
    // face inward (as in Ray Tracing: The Next Week's boxes, which did not care): its signed
    // volume (divergence theorem, integral of p.n dA / 3) is then negative, and the medium
    // would fill the unbounded outside. Such a boundary is turned around, with a warning.
    Bounds3 bounds;
    for (size_t i = first; i < out.shapes.size(); ++i) bounds.expand(out.shapes[i]->bounds());
    Vec3f centre = (bounds.lo + bounds.hi) * 0.5f;
    double volume = 0;
    for (size_t i = first; i < out.shapes.size(); ++i) {
        const ShapeBuildPtr &sh = out.shapes[i];
        sh->setSamplingWeights({});  // uniform over the whole boundary
        const int n = 64;
        PCG32 rng(7, i);
        for (int k = 0; k < n; ++k) {
            SurfaceHit pt;
            const float uc = rng.nextFloat();  // (drawn first, as before: not left to the compiler)
            const Vec2f u = rng.next2D();
            float pdf = sh->sampleArea(u, uc, pt);
            if (pdf > 0) volume += dot(pt.p - centre, pt.ng) / (3.0 * pdf * n);
        }
    }
    if (volume < 0) {
        p.warn("the boundary's normals point into the region it encloses; the medium is put inside it anyway",
               {"boundary"});
        std::swap(mi.inside, mi.outside);
    }
    for (size_t i = first; i < out.shapes.size(); ++i) {
        const ShapeBuildPtr &s = out.shapes[i];
        s->setMaterial(interfaceMaterial());
        s->setMediumInterface(mi);
    }
}

void loadGroup(const Props &p, SceneBuilder &ctx, const Transform &xf, MaterialPtr mat, SurfaceOutput &out) {
    p.ignore({"split_method", "max_leaf_size"});  // a "bbh" surface: Embree builds the BVH
    for (const Props &c : p.array({"children", "surfaces"})) loadSurface(c, ctx, xf, mat, out);
}

// A surface factory appends what its entry yields; the registry's factories return it.
using SurfaceLoader = void (*)(const Props &, SceneBuilder &, const Transform &, MaterialPtr, SurfaceOutput &);
SurfaceRegistry::Factory surface(SurfaceLoader f) {
    return [f](const Props &p, LoadContext &ctx, const Transform &xf, MaterialPtr mat) {
        auto out = std::make_shared<SurfaceOutput>();
        f(p, static_cast<SceneBuilder &>(ctx), xf, std::move(mat), *out);  // (only loadSurface calls them)
        return out;
    };
}

}  // namespace

const SurfaceRegistry &surfaceRegistry() {
    static const SurfaceRegistry r = [] {
        SurfaceRegistry reg("surface");
        reg.add({"sphere"}, surface(loadSphere));
        reg.add({"quad"}, surface(loadQuad));
        reg.add({"disk"}, surface(loadDisk));
        reg.add({"triangle"}, surface(loadTriangle));
        reg.add({"mesh"}, surface(loadMesh));
        reg.add({"gltf", "glb"}, surface(loadGltfSurface));
        reg.add({"group", "bbh"}, surface(loadGroup));
        reg.add({"constant_medium"}, surface(loadConstantMedium));
        return reg;
    }();
    return r;
}

void loadSurface(const Props &p, SceneBuilder &ctx, const Transform &parent, MaterialPtr inherited,
                 SurfaceOutput &out) {
    if (!p.isObject()) p.fail("expected a surface object, got " + describeJson(p.raw()));
    // Lights that are not shapes (point, spot, sun) are entries of "surfaces" too.
    std::string type = p.type();
    bool isLight = lightRegistry().contains(type);
    if (!isLight && !surfaceRegistry().contains(type)) {
        std::vector<std::string> names = surfaceRegistry().allNames(), lights = lightRegistry().allNames();
        names.insert(names.end(), lights.begin(), lights.end());
        p.failAt(p.pathOf("type"), "unknown surface type \"" + p.raw()["type"].get<std::string>() + "\"" +
                                       didYouMean(type, names));
    }
    Transform xf = parent * p.getTransform({"transform"});
    // Media on either side: a boundary without a material is an invisible interface.
    const Medium *inside = ctx.medium(p, {"interior", "interior_medium"});
    const Medium *outside = ctx.medium(p, {"exterior", "exterior_medium"});
    bool hasMedia = p.has({"interior", "interior_medium"}) || p.has({"exterior", "exterior_medium"});
    if (hasMedia && !outside) outside = ctx.haze;
    if (hasMedia && !p.has({"material"}) && !inherited) inherited = interfaceMaterial();
    MaterialPtr mat = isLight ? nullptr : ctx.material(p, {"material"}, inherited);
    p.ignore({"name"});
    size_t first = out.shapes.size();
    if (isLight) {
        out.lights.push_back(lightRegistry().factory(p)(p, ctx, xf));
    } else {
        SurfaceOutput made = std::move(*surfaceRegistry().factory(p)(p, ctx, xf, mat));
        out.shapes.insert(out.shapes.end(), made.shapes.begin(), made.shapes.end());
        out.lights.insert(out.lights.end(), made.lights.begin(), made.lights.end());
    }
    for (size_t i = first; i < out.shapes.size(); ++i) {
        Shape &shape = *out.shapes[i];
        if (hasMedia) {
            shape.setMediumInterface({inside, outside, true});
            continue;
        }
        // Or named by its materials (darts' exporter puts them there, and an OBJ's usemtl
        // picks them per face); the surface's own win. A shape has one medium interface,
        // so all its faces must agree.
        const SceneBuilder::Media *media = nullptr;
        bool some = false, all = true;
        for (const Material *m : shape.materials()) {
            auto named = ctx.materialMedia.find(m);
            if (named == ctx.materialMedia.end()) {
                all = false;
                continue;
            }
            if (some && (named->second.interior != media->interior || named->second.exterior != media->exterior))
                all = false;
            media = &named->second;
            some = true;
        }
        if (!some) continue;
        if (!all)
            p.fail("the materials of this surface's faces name different media (or only some name any); a "
                   "surface has one inside and one outside medium, so split it by material or name its media on "
                   "the surface (\"interior\", \"exterior\")");
        shape.setMediumInterface({media->interior, media->exterior ? media->exterior : ctx.haze, true});
    }
    p.checkUnused();
}

}  // namespace musa
