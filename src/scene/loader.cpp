#include "scene/loader.h"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include "core/resources.h"
#include "integrators/integrator.h"
#include "lights/environment_map.h"
#include "media/factories.h"
#include "materials/factories.h"
#include "scene/load_context.h"
#include "scene/names.h"
#include "scene/registries.h"
#include "shapes/surfaces.h"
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

constexpr float kMaxFilterRadius = 32;  // pixels

/// A filter's `radius` (def when the filter is given by name alone, p null).
float filterRadius(const Props *p, float def) {
    if (!p) return def;
    float r = p->getPositive({"radius"}, def);
    if (r > kMaxFilterRadius)
        p->fail("expected a filter radius of at most " + std::to_string(int(kMaxFilterRadius)) + " pixels, got " +
                    describeJson(*p->find({"radius"})),
                {"radius"});
    return r;
}

/// The pixel filter of (canonical) type `type`, with its keys from p (null: the defaults);
/// errors are reported on the camera c at typeAt. Default radii follow the spelling a user
/// brings: pbrt-v4's "triangle" is 2 pixels wide each side, Mitsuba 3's "tent" 1; a
/// gaussian's radius is 3 sigma (pbrt-v4: "sigma"), or 4 standard deviations when given as
/// Mitsuba 3's "stddev".
PixelFilter makePixelFilter(const std::string &type, const Props *p, const Props &c, const JsonPath &typeAt) {
    if (type == "box") return PixelFilter::box(filterRadius(p, 0.5f));
    if (type == "tent") return PixelFilter::tent(filterRadius(p, 1));
    if (type == "triangle") return PixelFilter::tent(filterRadius(p, 2));
    if (type == "gaussian") {
        if (!p) return PixelFilter::gaussian(0.5f, 1.5f);
        bool stddev = p->has({"stddev"});
        float sigma = p->getPositive({"sigma", "stddev"}, 0.5f);
        if (sigma > kMaxFilterRadius) p->fail("expected a sigma of at most 32 pixels", {"sigma", "stddev"});
        PixelFilter f = PixelFilter::gaussian(sigma, filterRadius(p, std::min(kMaxFilterRadius, (stddev ? 4 : 3) * sigma)));
        if (!(f.pdf(Vec2f(0, 0)) > 0)) p->fail("the gaussian's radius is too small for its sigma", {"radius"});
        return f;
    }
    // Filters with negative lobes: pbrt-v4's "mitchell" (radius 2, B = C = 1/3) and "sinc"
    // (radius 4, tau 3); Mitsuba 3's "mitchell" (radius 2), "catmullrom" (B 0, C 1/2) and
    // "lanczos" (3 lobes: radius and tau).
    PixelFilter f;
    if (type == "mitchell" || type == "catmullrom" || type == "catmull_rom") {
        bool catmull = type != "mitchell";
        float b = catmull ? 0 : 1.0f / 3, c0 = catmull ? 0.5f : 1.0f / 3;
        if (p && !catmull) {
            b = p->getFloat({"B"}, b);
            c0 = p->getFloat({"C"}, c0);
        }
        f = PixelFilter::mitchell(filterRadius(p, 2), b, c0);
    } else if (type == "sinc" || type == "lanczos_sinc" || type == "lanczos") {
        float radius = 4, tau = 3;
        if (type == "lanczos") {
            int lobes = p ? p->getInt({"lobes"}, 3) : 3;
            if (lobes < 1 || float(lobes) > kMaxFilterRadius)
                p->fail("expected 1 to " + std::to_string(int(kMaxFilterRadius)) + " lobes, got " + std::to_string(lobes), {"lobes"});
            radius = tau = float(lobes);
        } else if (p) {
            tau = p->getPositive({"tau"}, tau);
        }
        f = PixelFilter::lanczosSinc(type == "lanczos" ? radius : filterRadius(p, radius), tau);
    } else {
        c.failAt(typeAt, "unknown pixel filter type \"" + type + "\"" +
                             didYouMean(type, {"box", "tent", "triangle", "gaussian", "mitchell", "catmullrom", "lanczos", "sinc"}));
    }
    // A pixel's value is its samples' signed mean: the filter must be positive at its centre
    // and in all.
    double integral = 0;
    for (int k = 0; k < 4096; ++k) integral += f.evaluate(Vec2f(f.radius() * (float(k) + 0.5f) / 2048 - f.radius(), 0));
    if (!(f.evaluate(Vec2f(0, 0)) > 0) || !(integral > 0))
        c.failAt(typeAt, "pixel filter \"" + f.describe() + "\" is not positive at its centre or does not integrate to a positive value");
    return f;
}

/// The camera's "filter": a type name, or an object with a "type" and the filter's keys.
PixelFilter loadPixelFilter(const Props &c) {
    const std::string key = c.keyOf({"filter", "rfilter"});
    if (key.empty()) return PixelFilter();
    const json &v = *c.find({"filter", "rfilter"});
    if (v.is_string()) return makePixelFilter(canonicalName(v.get<std::string>()), nullptr, c, c.pathOf(key));
    if (!v.is_object())
        c.failAt(c.pathOf(key), "expected a pixel filter (a type name or an object with a \"type\"), got " + describeJson(v));
    Props f = c.childAt(key);
    PixelFilter filter = makePixelFilter(f.type(), &f, c, f.pathOf("type"));
    f.checkUnused();
    return filter;
}

void loadCamera(const Props &root, Scene &scene) {
    if (!root.has({"camera"})) root.fail("missing required \"camera\"");
    Props c = root.child({"camera"});
    Transform xf = c.getTransform({"transform"});
    std::string type = c.type("perspective");
    if (type == "thinlens" || type == "thin_lens" || type == "pinhole") type = "perspective";
    if (type == "ortho") type = "orthographic";
    if (type == "environment" || type == "equirectangular") type = "spherical";
    if (type != "perspective" && type != "orthographic" && type != "spherical")
        c.failAt(c.pathOf("type"), "unknown camera type \"" + c.raw()["type"].get<std::string>() + "\"" +
                                       didYouMean(type, {"perspective", "orthographic", "spherical"}));
    // Keys that have no meaning for a projection are refused by name.
    auto refuse = [&](Keys keys, const std::string &why) {
        if (c.has(keys)) c.fail("\"" + c.keyOf(keys) + "\" has no meaning for " + why, keys);
    };
    if (type == "orthographic")
        refuse({"vfov", "vertical_fov", "fov"}, "an orthographic camera (its image is \"height\" units high)");
    if (type == "spherical") {
        refuse({"vfov", "vertical_fov", "fov"}, "a spherical camera (it sees every direction)");
        refuse({"fdist", "focus_distance"}, "a spherical camera (it has no lens)");
        refuse({"aperture"}, "a spherical camera (it has no lens)");
        refuse({"aperture_diameter"}, "a spherical camera (it has no lens)");
        std::string mapping = canonicalName(c.getString({"mapping"}, "equirectangular"));
        if (mapping != "equirectangular")
            c.fail("a spherical camera's mapping must be \"equirectangular\" (the environment map's lat-long), got \"" +
                       mapping + "\"",
                   {"mapping"});
    }
    float vfov = type == "perspective" ? c.getPositive({"vfov", "vertical_fov", "fov"}, 90) : 90;
    if (vfov >= 180) c.fail("expected a vertical field of view below 180 degrees", {"vfov", "vertical_fov", "fov"});
    float imageHeight = type == "orthographic" ? c.getPositive({"height"}, 2) : 2;
    float fdist = type == "spherical" ? 1 : c.getPositive({"fdist", "focus_distance"}, 1);
    float aperture = type == "spherical" ? 0 : c.getPositive({"aperture"}, 0, true);
    if (type != "spherical" && c.has({"aperture_diameter"})) aperture = c.getPositive({"aperture_diameter"}, 0, true) / 2;
    int w = 512, h = 512;
    if (const json *r = c.find({"resolution"})) {
        JsonPath at = c.pathOf(c.keyOf({"resolution"}));
        Vec2f res = c.getVec2({"resolution"}, Vec2f(512, 512));
        if (res.x != std::floor(res.x) || res.y != std::floor(res.y) || res.x < 1 || res.y < 1 ||
            res.x > kMaxResolution || res.y > kMaxResolution)
            c.failAt(at, "expected a resolution of whole numbers between 1 and " + std::to_string(kMaxResolution) +
                             " per side, got " + describeJson(*r));
        w = int(res.x);
        h = int(res.y);
    }
    c.ignore({"medium"});  // read once media exist (buildScene)
    if (type == "orthographic") scene.camera = Camera::orthographic(xf, imageHeight, fdist, aperture, w, h);
    else if (type == "spherical") scene.camera = Camera::spherical(xf, w, h);
    else scene.camera = Camera(xf, vfov, fdist, aperture, w, h);
    scene.camera.setFilter(loadPixelFilter(c));
    c.checkUnused();
}

void loadSampler(const Props &root, Scene &scene) {
    if (!root.has({"sampler"})) {
        scene.sampler = std::make_unique<SobolSampler>(1, 53);
        return;
    }
    Props s = root.child({"sampler"});
    int spp = s.getInt({"samples", "sample_count", "spp"}, 1);
    if (spp < 1 || spp > (1 << 24)) s.fail("expected samples between 1 and 16777216, got " + std::to_string(spp), {"samples"});
    std::string type;
    if (!s.has({"type"})) {
        type = "sobol";
    } else {
        type = s.type();
    }
    static const std::vector<std::string> known = {"stratified", "oa", "psobol2d", "stochastic_sobol"};
    if (type == "independent") {
        scene.sampler = std::make_unique<IndependentSampler>(spp, 53);
    } else if (type == "sobol" || type == "padded_sobol" || type == "ssobol") {
        scene.sampler = std::make_unique<SobolSampler>(spp, 53);
    } else if (type == "zsobol") {
        scene.sampler = std::make_unique<ZSobolSampler>(spp, 53);
    } else if (type == "cmj") {
        scene.sampler = std::make_unique<CMJSampler>(spp, 53);
    } else if (std::find(known.begin(), known.end(), type) != known.end()) {
        s.warn("sampler \"" + type + "\" is not implemented; using \"sobol\" (also stratified in 2D)", {"type"});
        scene.sampler = std::make_unique<SobolSampler>(spp, 53);
    } else {
        s.failAt(s.pathOf("type"), "unknown sampler type \"" + s.raw()["type"].get<std::string>() + "\"" +
                                       didYouMean(type, {"independent", "cmj", "sobol", "zsobol"}));
    }
    s.ignore({"dimension", "randomize", "seed"});
    s.checkUnused();
}

// darts' "accelerator" picks its own BVH ("bbh", split method, leaf size): Embree builds
// musa's, so those keys are accepted and ignored; "compact" picks the BVH's memory layout.
void loadAccelerator(const Props &root, LoadContext &ctx, Scene &scene) {
    if (!root.has({"accelerator"})) return;
    Props a = root.child({"accelerator"});
    ctx.instancing = a.getBool({"instancing"}, true);
    a.ignore({"type", "split_method", "max_leaf_size", "max_prims_in_node", "max_depth"});
    if (const json *c = a.find({"compact"})) {
        if (c->is_string() && c->get<std::string>() == "auto") scene.bvhLayout = EmbreeScene::Layout::Auto;
        else if (c->is_boolean()) scene.bvhLayout = c->get<bool>() ? EmbreeScene::Layout::Compact : EmbreeScene::Layout::Fast;
        else a.failAt(a.pathOf(a.keyOf({"compact"})), "expected true, false or \"auto\", got " + describeJson(*c));
    }
    a.checkUnused();
}

void loadIntegrator(const Props &root, LoadContext &ctx, Scene &scene) {
    if (!root.has({"integrator"})) {
        json def = {{"type", "path_tracer_mats"}, {"max_bounces", 64}};
        Props p(def, ctx.source, {});
        scene.integrator = integratorRegistry().create(p, ctx);
        return;
    }
    scene.integrator = integratorRegistry().create(root.child({"integrator"}), ctx);
}

/// "portal": four corners of a rectangle in order, or "portals": a list of them.
std::vector<EnvironmentMap::Portal> loadPortals(const Props &p) {
    std::vector<EnvironmentMap::Portal> portals;
    auto one = [&](const json &v, const JsonPath &at) {
        const char *expected = "expected a portal: four corners of a rectangle in order, [[x, y, z], ...]";
        if (!v.is_array() || v.size() != 4) p.failAt(at, std::string(expected) + ", got " + describeJson(v));
        Vec3f c[4];
        for (size_t i = 0; i < 4; ++i) {
            JsonPath ai = at;
            ai.push_back(i);
            c[i] = p.toVec3(v[i], ai);
        }
        Vec3f ex = c[1] - c[0], ey = c[3] - c[0];
        float lx = length(ex), ly = length(ey);
        bool rect = lx > 0 && ly > 0 && std::isfinite(lx) && std::isfinite(ly) &&
                    std::abs(dot(ex, ey)) <= 1e-3f * lx * ly &&
                    length(c[0] + ex + ey - c[2]) <= 1e-3f * std::max(lx, ly);
        if (!rect) p.failAt(at, std::string(expected) + "; these corners do not make a rectangle");
        if (portals.size() == size_t(EnvironmentMap::kMaxPortals))
            p.failAt(at, "at most " + std::to_string(EnvironmentMap::kMaxPortals) + " portals");
        portals.push_back({c[0], ex, ey});
    };
    if (const json *v = p.find({"portal"})) one(*v, p.pathOf(p.keyOf({"portal"})));
    if (const json *v = p.find({"portals"})) {
        JsonPath at = p.pathOf(p.keyOf({"portals"}));
        if (!v->is_array()) p.failAt(at, "expected a list of portals, got " + describeJson(*v));
        for (size_t i = 0; i < v->size(); ++i) {
            JsonPath ai = at;
            ai.push_back(i);
            one((*v)[i], ai);
        }
    }
    return portals;
}

/// An environment map object: {"type": "envmap", "filename", "scale", "transform" or
/// "mapping", "portals"}, and what darts' exporter adds from Blender's Environment
/// Texture node ("output": "color", "interpolation", "raw").
void loadEnvironmentMap(const Props &p, LoadContext &ctx, Scene &scene) {
    std::string type = p.type();
    if (type != "envmap" && type != "env_map" && type != "environment_map")
        p.failAt(p.pathOf("type"), "unknown background type \"" + p.raw()["type"].get<std::string>() + "\"" +
                                       didYouMean(type, {"envmap", "background"}) +
                                       "; a colour background is a number or [r, g, b]");
    auto img = ctx.image(p, {"filename"}, p.getBool({"raw"}, false));
    float scale = p.getPositive({"scale"}, 1, true);
    Transform xf = p.getTransform({"transform"});
    if (p.has({"mapping"})) {
        Props m = p.child({"mapping"});
        xf = m.getTransform({"transform"}) * xf;
        m.ignore({"type"});
        m.checkUnused();
    }
    if (p.getString({"output"}, "color") != "color") p.fail("an environment map's output is its colour", {"output"});
    std::string filter = p.getString({"interpolation"}, "linear");
    if (filter != "linear") p.warn("an environment map is looked up bilinearly, not \"" + filter + "\"", {"interpolation"});
    scene.environment = std::make_shared<EnvironmentMap>(img, scale, xf, loadPortals(p));
    p.checkUnused();
}

void loadBackgroundValue(const Props &parent, Keys key, LoadContext &ctx, Scene &scene) {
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
        loadEnvironmentMap(p, ctx, scene);
        return;
    }
    Vec3f c = parent.toVec3(*b, at);
    if (c.x < 0 || c.y < 0 || c.z < 0) parent.failAt(at, "expected a non-negative colour, got " + describeJson(*b));
    scene.background = Color3(c.x, c.y, c.z);
}

void loadBackground(const Props &root, LoadContext &ctx, Scene &scene) { loadBackgroundValue(root, {"background"}, ctx, scene); }

void loadMedia(const Props &root, LoadContext &ctx) {
    for (const Props &m : root.array({"media"})) {
        if (!m.isObject()) m.fail("expected a medium object, got " + describeJson(m.raw()));
        std::string name = m.getString({"name"});
        if (ctx.namedMedia.count(name)) m.fail("a medium named \"" + name + "\" already exists", {"name"});
        ctx.keepMedium(createMedium(m), m);
        ctx.namedMedia[name] = ctx.allMedia.back();
    }
    ctx.haze = ctx.medium(root, {"medium"});
}

void loadMaterials(const Props &root, LoadContext &ctx) {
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
void checkMediaResolvable(const Scene &scene, const LoadContext &ctx) {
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

std::unique_ptr<Scene> buildScene(const json &doc, std::shared_ptr<SceneSource> src) {
    Props root(doc, src, {});
    if (!doc.is_object()) root.fail("expected a JSON object at the top level, got " + describeJson(doc));
    if (doc.contains("type") && doc["type"] == "tests")
        root.fail("this is a darts test file (\"type\": \"tests\"), not a scene");
    auto scene = std::make_unique<Scene>();
    LoadContext ctx(src);
    ctx.defaultMaterial = makeLambertian(std::make_shared<ConstantTexture>(Color3(0.8f)));

    loadCamera(root, *scene);
    loadSampler(root, *scene);
    loadMedia(root, ctx);
    loadMaterials(root, ctx);  // before surfaces, whatever the order in the file
    loadIntegrator(root, ctx, *scene);
    loadBackground(root, ctx, *scene);
    loadAccelerator(root, ctx, *scene);
    scene->media = ctx.allMedia;
    countMeshFiles(root, ctx);
    SurfaceOutput surfaces;
    for (const Props &s : root.array({"surfaces"})) loadSurface(s, ctx, Transform(), nullptr, surfaces);
    scene->shapes = std::move(surfaces.shapes);
    scene->extraLights = std::move(surfaces.lights);
    bool deltaLights = false;
    for (auto &l : scene->extraLights) deltaLights |= l->isDelta();
    if (deltaLights && !scene->integrator->samplesLights())
        root.warn("the scene has point, spot or angle-0 sun lights, which only light sampling can see; "
                  "this integrator will render them black (use path_tracer_nee or path_tracer_mis)",
                  {"integrator"});
    root.checkUnused(kTopLevelKeys);
    if (scene->shapes.empty() && scene->extraLights.empty()) root.warn("the scene has no surfaces");
    try {
        scene->build();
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
    return scene;
}

}  // namespace

std::unique_ptr<Scene> loadSceneFromString(const std::string &text, const std::string &filename,
                                           const LoadOptions &opts) {
    auto src = std::make_shared<SceneSource>();
    src->filename = filename;
    src->text = text;
    src->dir = std::filesystem::absolute(std::filesystem::path(filename)).parent_path();
    src->printWarnings = opts.printWarnings;
    src->allowUnknownKeys = opts.allowUnknownKeys;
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

std::unique_ptr<Scene> loadScene(const std::string &path, const LoadOptions &opts) {
    return loadSceneFromString(readSceneFile(path), path, opts);
}

}  // namespace musa
