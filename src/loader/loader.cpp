#include "loader/loader.h"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include "cameras/registry.h"
#include "core/image.h"
#include "core/resources.h"
#include "integrators/integrator.h"
#include "integrators/registry.h"
#include "lights/registry.h"
#include "loader/gltf.h"
#include "loader/mitsuba_xml.h"
#include "loader/scene_builder.h"
#include "loader/surfaces.h"
#include "materials/factories.h"
#include "media/registry.h"
#include "samplers/registry.h"
#include "samplers/sampler.h"
#include "textures/constant.h"

namespace musa {

namespace {

const std::vector<std::string> kTopLevelKeys = {"camera",    "sampler",  "integrator", "accelerator", "background",
                                                "materials", "surfaces", "media",      "medium"};

// Start of the token that ends just before byte `end` (nlohmann reports token ends).
size_t tokenStart(const std::string &text, size_t end) {
    if (end == 0 || end > text.size()) return std::min(end, text.size());
    size_t last = end - 1;
    if (text[last] == '"' && last > 0) {
        size_t i = last;
        while (i > 0) {
            --i;
            if (text[i] == '"' && (i == 0 || text[i - 1] != '\\')) return i;
        }
        return last;
    }
    auto tokenChar = [](char c) { return std::isalnum((unsigned char)c) || c == '.' || c == '-' || c == '+'; };
    if (!tokenChar(text[last])) return last;
    size_t i = last;
    while (i > 0 && tokenChar(text[i - 1])) --i;
    return i;
}

/// What follows nlohmann's "parse error at line L, column C: " in its message (the
/// position is reported from the byte offset instead); the whole message without it.
std::string parseErrorDetail(const std::string &msg) {
    const std::string key = "parse error at line ", mid = ", column ";
    auto digits = [&](size_t a, size_t b) {
        return b > a && std::all_of(msg.begin() + long(a), msg.begin() + long(b),
                                    [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
    };
    size_t p = msg.find(key);
    size_t c = p == std::string::npos ? p : msg.find(mid, p + key.size());
    size_t e = c == std::string::npos ? c : msg.find(": ", c + mid.size());
    if (e == std::string::npos || !digits(p + key.size(), c) || !digits(c + mid.size(), e)) return msg;
    return msg.substr(e + 2);
}

// Scene objects nest (groups, blends of blends, mixes of textures) and are loaded
// recursively: a bound on the nesting keeps absurd files from exhausting the stack.
constexpr size_t kMaxNesting = 256;

json parseJson(const std::string &text, const std::string &filename) {
    if (auto at = findNestingDeeperThan(text, kMaxNesting)) {
        auto [line, col] = lineColumn(text, *at);
        throw SceneError(filename + ":" + std::to_string(line) + ":" + std::to_string(col) + ": nested more than " +
                         std::to_string(kMaxNesting) + " levels deep");
    }
    try {
        return json::parse(text, nullptr, true, /*ignore_comments=*/true);
    } catch (const json::parse_error &e) {
        // nlohmann: "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ..."
        std::string msg = e.what();
        std::string detail = parseErrorDetail(msg);
        auto [line, col] = lineColumn(text, tokenStart(text, e.byte));
        throw SceneError(filename + ":" + std::to_string(line) + ":" + std::to_string(col) + ": " + detail);
    } catch (const json::out_of_range &e) {
        // "number overflow parsing '1e999'": locate the literal in the text.
        std::string msg = e.what();
        std::string where = filename;
        auto q0 = msg.find('\''), q1 = msg.rfind('\'');
        if (q0 != std::string::npos && q1 > q0) {
            std::string lit = msg.substr(q0 + 1, q1 - q0 - 1);
            size_t at = text.find(lit);
            if (at != std::string::npos) {
                auto [line, col] = lineColumn(text, at);
                where += ":" + std::to_string(line) + ":" + std::to_string(col);
            }
            throw SceneError(where + ": number " + lit + " is out of range");
        }
        throw SceneError(where + ": " + msg);
    }
}

void loadCamera(const Props &root, SceneBuilder &ctx, Scene &scene) {
    if (!root.has({"camera"})) root.fail("missing required \"camera\"");
    scene.camera = *cameraRegistry().create(root.child({"camera"}), ctx);
}

void loadSampler(const Props &root, SceneBuilder &ctx, Scene &scene) {
    static const json none = json::object();  // no "sampler": the default type at 1 spp
    Props s = root.has({"sampler"}) ? root.child({"sampler"}) : Props(none, ctx.source, {});
    scene.sampler = samplerRegistry().create(s, ctx)->clone();
}

// darts' "accelerator" picks its own BVH ("bbh", split method, leaf size): Embree builds
// musa's, so those keys are accepted and ignored; "compact" picks the BVH's memory layout.
void loadAccelerator(const Props &root, SceneBuilder &ctx, Scene &scene) {
    if (!root.has({"accelerator"})) return;
    Props a = root.child({"accelerator"});
    ctx.instancing = a.getBool({"instancing"}, true);
    scene.robustTraversal = a.getBool({"robust"}, true);
    ctx.embreeSpheres = a.getChoice({"spheres"}, {"analytic", "embree"}, "analytic") == "embree";
    a.ignore({"type", "split_method", "max_leaf_size", "max_prims_in_node", "max_depth"});
    if (const json *c = a.find({"compact"})) {
        if (c->is_string() && c->get<std::string>() == "auto") scene.bvhLayout = EmbreeScene::Layout::Auto;
        else if (c->is_boolean()) scene.bvhLayout = c->get<bool>() ? EmbreeScene::Layout::Compact : EmbreeScene::Layout::Fast;
        else a.failAt(a.pathOf(a.keyOf({"compact"})), "expected true, false or \"auto\", got " + describeJson(*c));
    }
    a.checkUnused();
}

std::shared_ptr<const Integrator> loadIntegrator(const Props &root, SceneBuilder &ctx) {
    if (!root.has({"integrator"})) {
        json def = {{"type", "path_tracer_mats"}, {"max_bounces", 64}};
        Props p(def, ctx.source, {});
        return integratorRegistry().create(p, ctx);
    }
    return integratorRegistry().create(root.child({"integrator"}), ctx);
}

void loadBackgroundValue(const Props &parent, Keys key, SceneBuilder &ctx, Scene &scene) {
    const json *b = parent.find(key);
    if (!b) return;
    JsonPath at = parent.pathOf(parent.keyOf(key));
    if (b->is_object()) {
        Props p = parent.child(key);
        // darts' exporter: {"type": "background", "color": <colour or envmap>} (Blender's
        // World Background node).
        if (p.type() == "background") {
            if (!p.has({"color"})) p.fail("missing required \"color\" (a colour or an envmap)");
            loadBackgroundValue(p, {"color"}, ctx, scene);
            p.checkUnused();
            return;
        }
        scene.environment = backgroundRegistry().create(p, ctx);
        return;
    }
    Vec3f c = parent.toVec3(*b, at);
    if (c.x < 0 || c.y < 0 || c.z < 0) parent.failAt(at, "expected a non-negative colour, got " + describeJson(*b));
    scene.background = Color3(c.x, c.y, c.z);
}

void loadBackground(const Props &root, SceneBuilder &ctx, Scene &scene) { loadBackgroundValue(root, {"background"}, ctx, scene); }

void loadMedia(const Props &root, SceneBuilder &ctx) {
    for (const Props &m : root.array({"media"})) {
        if (!m.isObject()) m.fail("expected a medium object, got " + describeJson(m.raw()));
        std::string name = m.getString({"name"});
        if (ctx.namedMedia.count(name)) m.fail("a medium named \"" + name + "\" already exists", {"name"});
        ctx.keepMedium(mediumRegistry().create(m, ctx), m);
        ctx.namedMedia[name] = ctx.allMedia.back();
    }
    ctx.haze = ctx.medium(root, {"medium"});
}

void loadMaterials(const Props &root, SceneBuilder &ctx) {
    for (const Props &m : root.array({"materials"})) {
        if (!m.isObject()) m.fail("expected a material object, got " + describeJson(m.raw()));
        std::string name = m.getString({"name"});
        if (ctx.namedMaterials.count(name)) m.fail("a material named \"" + name + "\" already exists", {"name"});
        ctx.namedMaterials[name] = ctx.createMaterial(m);
    }
}

/// A free-flight step shorter than the spacing of float coordinates where a medium is
/// cannot move a point: a walk inside it stays where it entered, lights it wrongly, and
/// with an albedo of 1 never ends (a density of 1e30 in a unit sphere hung the render).
/// So the mean free path 1 / sigma_t must be at least that spacing: 2^-23 of the largest
/// coordinate of the shapes the medium fills or surrounds, or of the camera for its
/// medium and the scene-wide one.
void checkMediaResolvable(const Scene &scene, const SceneBuilder &ctx) {
    auto largest = [](const Bounds3 &b) { return std::max(maxComponent(abs(b.lo)), maxComponent(abs(b.hi))); };
    Vec3f eye = scene.camera.toWorld().point(Vec3f(0));
    for (const auto &[m, origin] : ctx.mediumOrigins) {
        float scale = 0;
        bool used = false;
        if (m == scene.cameraMedium || m == ctx.haze) {
            scale = maxComponent(abs(eye));
            used = true;
        }
        if (!m->homogeneous())  // walks step only inside the grid's box
            for (int c = 0; c < 8; ++c)
                scale = std::max(scale, maxComponent(abs(m->gridToWorld().point(Vec3f(float(c & 1), float(c >> 1 & 1), float(c >> 2))))));
        for (const auto &shape : scene.shapes) {
            const MediumInterface &mi = shape->mediumInterface();
            if (!mi.set || (mi.inside != m && mi.outside != m)) continue;
            Bounds3 b = shape->bounds();
            if (b.valid()) scale = std::max(scale, largest(b));
            used = true;
        }
        float sigmaT = m->majorant(), spacing = std::ldexp(std::max(scale, 1e-30f), -23);
        if (!used || !(sigmaT * spacing > 1)) continue;
        char msg[400];
        std::snprintf(msg, sizeof msg,
                      "a density (sigma_t) of %.3g has a mean free path of %.3g, shorter than the spacing of float "
                      "coordinates where the medium is (%.3g, at %.3g from the origin), so walks in it cannot move; "
                      "expected a density below %.3g",
                      double(sigmaT), 1 / double(sigmaT), double(spacing), double(scale), 1 / double(spacing));
        origin.fail(msg);
    }
}

LoadedScene buildScene(const json &doc, std::shared_ptr<SceneSource> src) {
    Props root(doc, src, {});
    if (!doc.is_object()) root.fail("expected a JSON object at the top level, got " + describeJson(doc));
    if (doc.contains("type") && doc["type"] == "tests")
        root.fail("this is a darts test file (\"type\": \"tests\"), not a scene");
    auto scene = std::make_unique<Scene>();
    SceneBuilder ctx(src);
    ctx.defaultMaterial = makeLambertian(std::make_shared<ConstantTexture>(Color3(0.8f)));

    loadCamera(root, ctx, *scene);
    loadSampler(root, ctx, *scene);
    loadMedia(root, ctx);
    loadMaterials(root, ctx);  // before surfaces, whatever the order in the file
    std::shared_ptr<const Integrator> integrator = loadIntegrator(root, ctx);
    loadBackground(root, ctx, *scene);
    loadAccelerator(root, ctx, *scene);
    scene->media = ctx.allMedia;
    countMeshFiles(root, ctx);
    SurfaceOutput surfaces;
    for (const Props &s : root.array({"surfaces"})) loadSurface(s, ctx, Transform(), nullptr, surfaces);
    scene->extraLights = std::move(surfaces.lights);
    bool deltaLights = false;
    for (auto &l : scene->extraLights) deltaLights |= l->isDelta();
    if (deltaLights && !integrator->samplesLights())
        root.warn("the scene has point, spot or angle-0 sun lights, which only light sampling can see; "
                  "this integrator will render them black (use path_tracer_nee or path_tracer_mis)",
                  {"integrator"});
    root.checkUnused(kTopLevelKeys);
    if (surfaces.shapes.empty() && scene->extraLights.empty()) root.warn("the scene has no surfaces");
    try {
        scene->build(std::move(surfaces.shapes));
    } catch (const std::exception &e) {
        throw SceneError(src->filename + ": " + e.what());
    }
    scene->media = ctx.allMedia;
    // The camera's medium: as given, else the one whose closed boundary contains it.
    Props cam = root.child({"camera"});
    if (cam.has({"medium"})) {
        scene->cameraMedium = ctx.medium(cam, {"medium"});
    } else if (!scene->media.empty()) {
        scene->cameraMedium = scene->mediumAt(scene->camera.toWorld().point(Vec3f(0)), ctx.haze);
    }
    checkMediaResolvable(*scene, ctx);
    scene->warnings = src->warnings;
    scene->files = src->files;
    return {std::move(scene), std::move(integrator)};
}

}  // namespace

LoadedScene loadSceneFromString(const std::string &text, const std::string &filename, const LoadOptions &opts) {
    auto src = std::make_shared<SceneSource>();
    src->filename = filename;
    src->text = text;
    src->dir = std::filesystem::absolute(std::filesystem::path(filename)).parent_path();
    src->printWarnings = opts.printWarnings;
    src->allowUnknownKeys = opts.allowUnknownKeys;
    if (fileExtension(filename) == ".xml") {  // a Mitsuba 3 scene
        json doc = translateMitsubaXml(text, filename, opts.parameters, *src);
        return buildScene(doc, src);
    }
    if (fileExtension(filename) == ".gltf" || fileExtension(filename) == ".glb") {  // a glTF 2.0 scene
        json doc = gltfSceneJson(text, filename, *src);
        return buildScene(doc, src);
    }
    json doc = parseJson(text, filename);
    return buildScene(doc, src);
}

std::string readSceneFile(const std::string &path) {
    try {
        return readFileBytes(path, uint64_t(1) << 30);
    } catch (const FileError &e) {
        if (e.kind == FileError::NotFound) throw SceneError(path + ": scene file not found");
        if (e.kind == FileError::Directory) throw SceneError(path + ": is a directory, not a scene file");
        throw SceneError(path + ": " + e.what());
    } catch (const std::exception &e) {  // (checkMemory)
        throw SceneError(path + ": " + e.what());
    }
}

LoadedScene loadScene(const std::string &path, const LoadOptions &opts) {
    return loadSceneFromString(readSceneFile(path), path, opts);
}

}  // namespace musa
