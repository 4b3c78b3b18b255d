// Mitsuba 3 XML -> darts JSON. The XML is read into plugin elements (a type tag such as
// <bsdf>, a `type`, an optional `id` and `name`, typed properties, nested plugins and
// <ref>s), then each is written as the musa object of the same meaning, with Mitsuba's
// defaults filled in where musa's differ (docs/mitsuba-xml.md).
#include "loader/mitsuba_xml.h"
#include <pugixml.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>
#include "core/image.h"
#include "core/transform.h"
#include "params/json_locate.h"
#include "params/props.h"
#include "core/resources.h"
#include "params/names.h"

namespace musa {

namespace {

using json = nlohmann::json;
constexpr int kMaxIncludeDepth = 16;
constexpr size_t kMaxXmlBytes = size_t(1) << 28;

/// One file of the scene (the scene itself or an <include>d one): its text, kept for
/// locating elements, and its parsed document.
struct XmlFile {
    std::string path, text;
    pugi::xml_document doc;
};

class Translator {
public:
    Translator(const std::string &filename, const XmlParameters &params, SceneSource &src)
        : params_(params), src_(src), dir_(std::filesystem::absolute(filename).parent_path()) {}

    json translate(const std::string &text, const std::string &filename) {
        const XmlFile &f = parse(text, filename);
        pugi::xml_node scene = f.doc.child("scene");
        if (!scene) fail(f.doc.first_child(), "expected a <scene> element at the top");
        checkVersion(scene);
        including_.insert(std::filesystem::absolute(filename).lexically_normal().string());
        for (pugi::xml_node d : scene.children("default")) {
            const std::string name = d.attribute("name").value();
            if (name.empty()) fail(d, "a <default> needs a name");
            if (!d.attribute("value")) fail(d, "<default name=\"" + name + "\"> needs a value");
            if (!params_.count(name)) params_[name] = d.attribute("value").value();
        }
        collect(scene, 0);
        json doc = json::object();
        doc_ = &doc;
        doc["surfaces"] = json::array();
        bool sensor = false, integrator = false;
        for (pugi::xml_node n : elements_) {
            const std::string tag = n.name();
            if (tag == "sensor") {
                if (sensor) fail(n, "a second <sensor>: musa renders one camera per scene");
                sensor = true;
                writeSensor(n, doc);
            } else if (tag == "integrator") {
                if (integrator) fail(n, "a second <integrator>");
                integrator = true;
                doc["integrator"] = writeIntegrator(n);
                note("integrator", n);
            } else if (tag == "shape") {
                writeShape(n, doc["surfaces"]);
            } else if (tag == "emitter") {
                writeEmitter(n, doc);
            } else if (tag == "bsdf" || tag == "texture" || tag == "medium") {
                // (used through their ids)
            } else {
                fail(n, "unknown element <" + tag + ">" +
                            didYouMean(tag, {"sensor", "integrator", "shape", "emitter", "bsdf", "texture", "default",
                                             "include", "path"}));
            }
        }
        if (!sensor) fail(scene, "the scene has no <sensor>");
        if (!integrator) doc["integrator"] = {{"type", "path_tracer_mis"}, {"max_bounces", kManyBounces}};
        return doc;
    }

private:
    static constexpr int kManyBounces = 1 << 16;  // Mitsuba's max_depth -1 (no limit)

    // ---- files, locations, errors ----

    const XmlFile &parse(const std::string &text, const std::string &path) {
        if (text.size() > kMaxXmlBytes) throw SceneError(path + ": larger than 256 MiB");
        auto f = std::make_unique<XmlFile>();
        f->path = path;
        f->text = text;
        pugi::xml_parse_result r = f->doc.load_buffer(f->text.data(), f->text.size(), pugi::parse_default);
        if (!r) {
            auto [line, col] = lineColumn(f->text, size_t(std::max<ptrdiff_t>(0, r.offset)));
            throw SceneError(path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": malformed XML: " +
                             r.description());
        }
        files_.push_back(std::move(f));
        return *files_.back();
    }

    const XmlFile &fileOf(pugi::xml_node n) const {
        pugi::xml_node root = n.root();
        for (const auto &f : files_)
            if (f->doc == root) return *f;
        return *files_.front();
    }
    std::string where(pugi::xml_node n) const {
        const XmlFile &f = fileOf(n);
        const ptrdiff_t off = n.offset_debug();
        if (off < 0) return f.path;
        auto [line, col] = lineColumn(f.text, size_t(off));
        return f.path + ":" + std::to_string(line) + ":" + std::to_string(col);
    }
    [[noreturn]] void fail(pugi::xml_node n, const std::string &message) const {
        throw SceneError(where(n) + ": " + message);
    }
    static std::string didYouMean(const std::string &name, const std::vector<std::string> &names) {
        std::string hint = musa::didYouMean(name, names);
        if (!hint.empty()) return hint;
        std::string list;
        for (const auto &n : names) list += (list.empty() ? "" : ", ") + n;
        return " (expected one of: " + list + ")";
    }
    /// Records that JSON path `path` came from element n (SceneSource::origins).
    void note(const std::string &path, pugi::xml_node n) { src_.origins[path] = where(n); }

    void checkVersion(pugi::xml_node scene) const {
        const std::string v = scene.attribute("version").value();
        if (v.empty()) fail(scene, "the <scene> has no version (expected version=\"3.0.0\" or \"2.x\")");
        const int major = std::atoi(v.c_str());
        if (major != 2 && major != 3)
            fail(scene, "scene version " + v + ": musa reads Mitsuba 3's format and the 2.x one (version=\"3.0.0\")");
    }

    /// The scene's top-level elements, <include>d files' in place; ids registered.
    void collect(pugi::xml_node parent, int depth) {
        for (pugi::xml_node n : parent.children()) {
            if (n.type() != pugi::node_element) continue;
            const std::string tag = n.name();
            if (tag == "default") continue;
            if (tag == "include") {
                if (depth >= kMaxIncludeDepth) fail(n, "<include>s nested more than 16 deep (a cycle?)");
                const std::string file = attr(n, "filename");
                const std::filesystem::path path = resolve(n, file);
                const std::string key = path.lexically_normal().string();
                if (including_.count(key)) fail(n, "<include> of " + file + " includes itself");
                std::string text;
                try {
                    text = readFileBytes(key, kMaxXmlBytes);
                } catch (const std::exception &e) {
                    fail(n, "<include> " + file + ": " + e.what());
                }
                src_.uses(key);
                const XmlFile &f = parse(text, key);
                pugi::xml_node inner = f.doc.child("scene");
                if (!inner) fail(n, "<include> " + file + ": expected a <scene> element in it");
                including_.insert(key);
                collect(inner, depth + 1);
                including_.erase(key);
                continue;
            }
            if (tag == "path") {
                dir_ = resolve(n, attr(n, "value"));
                continue;
            }
            registerIds(n);
            elements_.push_back(n);
        }
    }
    void registerIds(pugi::xml_node n) {
        if (pugi::xml_attribute id = n.attribute("id")) {
            if (ids_.count(id.value())) fail(n, "a second element with id \"" + std::string(id.value()) + "\"");
            ids_[id.value()] = n;
        }
        for (pugi::xml_node c : n.children())
            if (c.type() == pugi::node_element && isPlugin(c.name())) registerIds(c);
    }
    static bool isPlugin(const std::string &tag) {
        return tag == "bsdf" || tag == "texture" || tag == "shape" || tag == "emitter" || tag == "sensor" ||
               tag == "film" || tag == "sampler" || tag == "rfilter" || tag == "integrator" || tag == "medium" ||
               tag == "phase" || tag == "volume";
    }
    std::filesystem::path resolve(pugi::xml_node, const std::string &p) const {
        std::filesystem::path path(p);
        return path.is_absolute() ? path : (dir_ / path).lexically_normal();
    }

    // ---- attribute values ($name substitution) ----

    std::string attr(pugi::xml_node n, const char *name) const {
        pugi::xml_attribute a = n.attribute(name);
        if (!a) fail(n, std::string("<") + n.name() + "> needs a " + name + " attribute");
        return substitute(n, a.value());
    }
    std::string substitute(pugi::xml_node n, const std::string &v) const {
        std::string out;
        for (size_t i = 0; i < v.size(); ++i) {
            if (v[i] != '$') {
                out += v[i];
                continue;
            }
            size_t j = i + 1;
            while (j < v.size() && (std::isalnum((unsigned char)v[j]) || v[j] == '_')) ++j;
            const std::string name = v.substr(i + 1, j - i - 1);
            auto it = params_.find(name);
            if (name.empty() || it == params_.end())
                fail(n, "no value for $" + name + " (give it with -D " + name + "=... or a <default>)");
            out += it->second;
            i = j - 1;
        }
        return out;
    }
    std::vector<double> numbers(pugi::xml_node n, const std::string &text) const {
        std::vector<double> out;
        std::string t = text;
        std::replace(t.begin(), t.end(), ',', ' ');
        std::istringstream in(t);
        std::string word;
        while (in >> word) {
            char *end = nullptr;
            double x = std::strtod(word.c_str(), &end);
            if (end == word.c_str() || *end || !std::isfinite(x)) fail(n, "expected a number, got \"" + word + "\"");
            out.push_back(x);
        }
        return out;
    }
    double number(pugi::xml_node n) const {
        auto v = numbers(n, attr(n, "value"));
        if (v.size() != 1) fail(n, "expected one number in value");
        return v[0];
    }
    json vec3(pugi::xml_node n) const {
        if (n.attribute("value")) {
            auto v = numbers(n, attr(n, "value"));
            if (v.size() == 1) return {v[0], v[0], v[0]};
            if (v.size() != 3) fail(n, "expected 3 numbers in value");
            return {v[0], v[1], v[2]};
        }
        auto coord = [&](const char *c) { return n.attribute(c) ? numbers(n, substitute(n, n.attribute(c).value())).at(0) : 0.0; };
        return {coord("x"), coord("y"), coord("z")};
    }
    Vec3f toVec(const json &v) const { return Vec3f(float(v[0]), float(v[1]), float(v[2])); }

    /// A <transform>: its operations applied in order (each one after those before it).
    Transform transform(pugi::xml_node t) const {
        Transform m;
        for (pugi::xml_node op : t.children()) {
            if (op.type() != pugi::node_element) continue;
            const std::string kind = op.name();
            Transform step;
            if (kind == "translate") {
                step = Transform::translate(toVec(vec3(op)));
            } else if (kind == "scale") {
                json s = vec3(op);
                if (!op.attribute("value") && !op.attribute("x") && !op.attribute("y") && !op.attribute("z"))
                    fail(op, "<scale> needs value or x, y, z");
                if (!op.attribute("value")) {  // unset axes keep their scale
                    for (int i = 0; i < 3; ++i)
                        if (!op.attribute(i == 0 ? "x" : i == 1 ? "y" : "z")) s[i] = 1.0;
                }
                Vec3f sv = toVec(s);
                if (sv.x == 0 || sv.y == 0 || sv.z == 0) fail(op, "a scale of zero");
                step = Transform::scale(sv);
            } else if (kind == "rotate") {
                Vec3f axis = toVec(vec3(op));
                if (!(length(axis) > 0)) fail(op, "<rotate> needs a non-zero axis (x, y, z or value)");
                step = Transform::rotate(float(numbers(op, attr(op, "angle")).at(0)), axis);
            } else if (kind == "matrix") {
                auto v = numbers(op, attr(op, "value"));
                if (v.size() != 16 && v.size() != 9) fail(op, "expected 16 (or 9) numbers in a <matrix>");
                Mat4 mat = Mat4::identity();
                const int k = v.size() == 16 ? 4 : 3;
                for (int r = 0; r < k; ++r)
                    for (int c = 0; c < k; ++c) mat.m[r][c] = float(v[size_t(r * k + c)]);
                if (!mat.inverse()) fail(op, "the matrix is singular");
                step = Transform::fromMatrix(mat);
            } else if (kind == "lookat") {
                // Mitsuba's frame looks along +z with +x to the left; musa's look-at along -z
                // with +x to the right: the same frame, turned half a turn about y.
                const Vec3f o = toVec(vecAttr(op, "origin")), target = toVec(vecAttr(op, "target"));
                const Vec3f up = op.attribute("up") ? toVec(vecAttr(op, "up")) : Vec3f(0, 1, 0);
                try {
                    step = Transform::lookAt(o, target, up) * Transform::scale(Vec3f(-1, 1, -1));
                } catch (const std::invalid_argument &e) {
                    fail(op, std::string("<lookat>: ") + e.what());
                }
            } else {
                fail(op, "unknown transform operation <" + kind + ">" +
                             didYouMean(kind, {"translate", "rotate", "scale", "matrix", "lookat"}));
            }
            m = step * m;
        }
        return m;
    }
    json vecAttr(pugi::xml_node n, const char *name) const {
        auto v = numbers(n, attr(n, name));
        if (v.size() != 3) fail(n, std::string("expected 3 numbers in ") + name);
        return {v[0], v[1], v[2]};
    }
    static json matrixJson(const Transform &t) {
        json m = json::array();
        const Mat4 &a = t.matrix();
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) m.push_back(a.m[r][c]);
        return {{"matrix", m}};
    }

    // ---- plugins ----

    /// A plugin's properties, nested plugins (by name; unnamed in order) and refs.
    struct Plugin {
        pugi::xml_node node;
        std::string type;
        std::map<std::string, std::pair<json, pugi::xml_node>> values;
        std::map<std::string, pugi::xml_node> transforms;
        std::vector<std::pair<std::string, pugi::xml_node>> children;  // (name or "", plugin element)
    };

    Plugin read(pugi::xml_node n) {
        Plugin p;
        p.node = n;
        p.type = n.attribute("type") ? attr(n, "type") : "";
        for (pugi::xml_node c : n.children()) {
            if (c.type() != pugi::node_element) continue;
            const std::string tag = c.name();
            const std::string name = c.attribute("name") ? substitute(c, c.attribute("name").value()) : "";
            if (tag == "ref") {
                const std::string id = attr(c, "id");
                auto it = ids_.find(id);
                if (it == ids_.end()) fail(c, "no element has id \"" + id + "\"");
                p.children.push_back({name, it->second});
                continue;
            }
            if (isPlugin(tag)) {
                p.children.push_back({name, c});
                continue;
            }
            if (name.empty()) fail(c, "<" + tag + "> needs a name");
            if (p.values.count(name) || p.transforms.count(name)) fail(c, "a second value named \"" + name + "\"");
            if (tag == "float" || tag == "integer") {
                p.values[name] = {number(c), c};
            } else if (tag == "boolean") {
                const std::string v = attr(c, "value");
                if (v != "true" && v != "false") fail(c, "expected true or false, got \"" + v + "\"");
                p.values[name] = {v == "true", c};
            } else if (tag == "string") {
                p.values[name] = {attr(c, "value"), c};
            } else if (tag == "rgb" || tag == "color") {
                p.values[name] = {vec3(c), c};
            } else if (tag == "spectrum") {
                const std::string value = attr(c, "value");
                if (value.find(':') != std::string::npos || c.attribute("filename"))
                    fail(c, "a <spectrum> of wavelengths: musa renders in RGB; give a single value or an <rgb>");
                auto v = numbers(c, value);
                if (v.size() != 1)
                    fail(c, "a <spectrum> of wavelengths: musa renders in RGB; give a single value or an <rgb>");
                p.values[name] = {v[0], c};
            } else if (tag == "point" || tag == "vector") {
                p.values[name] = {vec3(c), c};
            } else if (tag == "transform") {
                p.transforms[name] = c;
            } else {
                fail(c, "unknown property element <" + tag + ">" +
                            didYouMean(tag, {"float", "integer", "boolean", "string", "rgb", "spectrum", "point",
                                             "vector", "transform", "ref"}));
            }
        }
        return p;
    }

    /// Enters a plugin reached through refs: fails on a ref cycle.
    struct Visit {
        Translator &t;
        pugi::xml_node n;
        Visit(Translator &tr, pugi::xml_node node) : t(tr), n(node) {
            if (!t.visiting_.insert(node.internal_object()).second)
                t.fail(node, "this element refers to itself through <ref>s");
        }
        ~Visit() { t.visiting_.erase(n.internal_object()); }
    };

    /// Fails on a value of the plugin not in `known`, naming the nearest (`kind`: "shape", ...).
    void onlyKnown(Plugin &p, std::initializer_list<const char *> known, const char *kind) const {
        for (auto &[name, v] : p.values) {
            const std::string &key = name;  // (clang 14 cannot capture a structured binding)
            if (std::find_if(known.begin(), known.end(), [&](const char *k) { return key == k; }) == known.end())
                fail(v.second, "unknown property \"" + name + "\" of a " + p.type + " " + kind +
                                   didYouMean(name, std::vector<std::string>(known.begin(), known.end())));
        }
    }

    /// F: (u, v) -> (u, 1 - v), between Mitsuba's uv (read down images) and musa's.
    static Transform uvFlip() { return Transform::translate(Vec3f(0, 1, 0)) * Transform::scale(Vec3f(1, -1, 1)); }

    /// Copies the plugin's values to out under the same names (musa reads Mitsuba's), but
    /// those in `skip`; values given as nested textures become texture objects.
    void copyValues(Plugin &p, json &out, const std::string &at, std::initializer_list<const char *> skip = {}) {
        for (auto &[name, v] : p.values) {
            const std::string &key = name;  // (clang 14 cannot capture a structured binding)
            if (std::find_if(skip.begin(), skip.end(), [&](const char *s) { return key == s; }) != skip.end()) continue;
            out[name] = v.first;
            note(at + "." + name, v.second);
        }
        for (auto &[name, c] : p.children)
            if (std::string(c.name()) == "texture") {
                if (name.empty()) fail(c, "a nested <texture> needs a name (the property it gives)");
                out[name] = writeTexture(c, at + "." + name);
            }
    }

    json writeTexture(pugi::xml_node n, const std::string &at) {
        Visit v(*this, n);
        Plugin p = read(n);
        note(at, n);
        json t = json::object();
        if (p.type == "bitmap") {
            t["type"] = "image";
            if (!p.values.count("filename")) fail(n, "a bitmap texture needs a filename");
            t["filename"] = resolve(n, p.values["filename"].first.get<std::string>()).string();
            copyValues(p, t, at, {"filename"});
            // Mitsuba looks the image up at to_uv(uv) with v running down it; musa's shapes carry
            // F(uv), F turning v to 1 - v (writeShape), and read up the image: so musa must look
            // up F(to_uv(F(uv))), and a texture's placement is what its lookups invert.
            if (p.transforms.count("to_uv")) {
                const Transform flip = uvFlip();
                t["transform"] = matrixJson((flip * transform(p.transforms["to_uv"]) * flip).inverse());
            }
        } else if (p.type == "checkerboard") {
            // Mitsuba's checks are laid out in its uv (to_uv's), which musa's shapes carry as
            // F(uv) (writeShape): the pattern is placed so that lookups reach to_uv(F(uv)).
            t["type"] = "checkerboard";
            copyValues(p, t, at);
            const Transform toUv = p.transforms.count("to_uv") ? transform(p.transforms["to_uv"]) : Transform();
            t["transform"] = matrixJson((toUv * uvFlip()).inverse());
        } else {
            fail(n, "unsupported texture type \"" + p.type + "\"" + didYouMean(p.type, {"bitmap", "checkerboard"}));
        }
        for (auto &[name, c] : p.transforms)
            if (name != "to_uv") fail(c, "unknown transform \"" + name + "\" of a texture (expected to_uv)");
        return t;
    }

    json writeBsdf(pugi::xml_node n, const std::string &at) {
        Visit v(*this, n);
        Plugin p = read(n);
        note(at, n);
        json b = json::object();
        auto ensure = [&](const char *key, json value) {
            if (!b.contains(key)) b[key] = std::move(value);
        };
        auto nestedBsdf = [&]() -> pugi::xml_node {
            pugi::xml_node only;
            for (auto &[name, c] : p.children)
                if (std::string(c.name()) == "bsdf") {
                    if (only) fail(c, "a second nested <bsdf>");
                    only = c;
                }
            if (!only) fail(n, "a " + p.type + " BSDF needs a nested <bsdf>");
            return only;
        };
        auto nestedTexture = [&](const char *name) -> pugi::xml_node {
            for (auto &[key, c] : p.children)
                if (std::string(c.name()) == "texture" && (key == name || key.empty())) return c;
            return {};
        };
        /// A float property that may be a nested texture (Mitsuba's weight, opacity).
        auto textureOr = [&](const char *name, double fallback) -> json {
            if (pugi::xml_node c = nestedTexture(name)) return writeTexture(c, at + "." + name);
            if (p.values.count(name)) {
                note(at + "." + name, p.values[name].second);
                return p.values[name].first;
            }
            return fallback;
        };
        auto onlyValues = [&](std::initializer_list<const char *> known) { onlyKnown(p, known, "BSDF"); };
        const std::string &t = p.type;
        if (t == "twosided") {
            b["type"] = "two_sided";
            b["nested"] = writeBsdf(nestedBsdf(), at + ".nested");
            return b;
        }
        if (t == "blendbsdf") {  // (1 - weight) first + weight second: a blend picking the second by weight
            onlyValues({"weight"});
            std::vector<pugi::xml_node> two;
            for (auto &[name, c] : p.children)
                if (std::string(c.name()) == "bsdf") two.push_back(c);
            if (two.size() != 2) fail(n, "a blendbsdf needs two nested <bsdf>s, got " + std::to_string(two.size()));
            return {{"type", "blend"}, {"a", writeBsdf(two[0], at + ".a")}, {"b", writeBsdf(two[1], at + ".b")},
                    {"amount", textureOr("weight", 0.5)}};
        }
        if (t == "mask") {  // the nested BSDF where opaque, a pass-through surface elsewhere
            onlyValues({"opacity"});
            return {{"type", "blend"}, {"a", {{"type", "transparent"}}}, {"b", writeBsdf(nestedBsdf(), at + ".b")},
                    {"amount", textureOr("opacity", 0.5)}};
        }
        if (t == "null") {
            onlyValues({});
            return {{"type", "transparent"}};
        }
        if (t == "normalmap") {
            onlyValues({});
            pugi::xml_node tex = nestedTexture("normalmap");
            if (!tex) fail(n, "a normalmap BSDF needs a nested <texture name=\"normalmap\">");
            return {{"type", "normal_map"}, {"normals", writeTexture(tex, at + ".normals")},
                    {"nested", writeBsdf(nestedBsdf(), at + ".nested")}};
        }
        if (t == "bumpmap") {
            onlyValues({"scale"});
            pugi::xml_node tex;  // (the height, whatever its name)
            for (auto &[name, c] : p.children)
                if (std::string(c.name()) == "texture") tex = c;
            if (!tex) fail(n, "a bumpmap BSDF needs a nested <texture> (the height)");
            json out = {{"type", "bump_map"}, {"height", writeTexture(tex, at + ".height")},
                        {"nested", writeBsdf(nestedBsdf(), at + ".nested")}};
            out["strength"] = p.values.count("scale") ? p.values["scale"].first : json(1.0);
            // Mitsuba differentiates the texture exactly; a step well inside a texel gives the
            // same slope of each bilinear patch (musa's default step averages across texels).
            out["distance"] = 1e-5;
            return out;
        }
        copyValues(p, b, at);
        if (t == "diffuse") {
            b["type"] = "lambertian";
            ensure("reflectance", 0.5);
        } else if (t == "conductor" || t == "roughconductor") {
            b["type"] = t == "conductor" ? "conductor" : "rough_conductor";
            if (!b.contains("eta") && !b.contains("k")) ensure("material", "none");
            if (t == "roughconductor") roughDefaults(b);
        } else if (t == "dielectric" || t == "thindielectric" || t == "roughdielectric") {
            b["type"] = t == "dielectric" ? "dielectric" : t == "thindielectric" ? "thin_dielectric" : "rough_dielectric";
            ensure("int_ior", "bk7");
            ensure("ext_ior", "air");
            if (t == "roughdielectric") roughDefaults(b);
        } else if (t == "plastic" || t == "roughplastic") {
            b["type"] = t == "plastic" ? "plastic" : "rough_plastic";
            ensure("diffuse_reflectance", 0.5);
            ensure("int_ior", 1.49);
            ensure("ext_ior", "air");
            if (t == "roughplastic") roughDefaults(b);
        } else if (t == "principled") {
            b["type"] = "principled";
            b["masking"] = "separable";
            b["clearcoat_model"] = "mitsuba";
        } else {
            fail(n, "unsupported BSDF type \"" + t + "\"" +
                        didYouMean(t, {"diffuse", "conductor", "roughconductor", "dielectric", "thindielectric",
                                       "roughdielectric", "plastic", "roughplastic", "twosided", "principled",
                                       "blendbsdf", "mask", "null", "normalmap", "bumpmap"}));
        }
        return b;
    }
    /// Mitsuba's rough materials: Beckmann, alpha 0.1, unless given, and its separable
    /// masking-shadowing.
    static void roughDefaults(json &b) {
        b["masking"] = "separable";
        if (!b.contains("distribution")) b["distribution"] = "beckmann";
        if (!b.contains("alpha") && !b.contains("alpha_u")) b["alpha"] = 0.1;
    }
    /// The shape's material: its area emitter, else its BSDF, else Mitsuba's default.
    json shapeMaterial(Plugin &p, const std::string &at) {
        pugi::xml_node bsdf, emitter;
        for (auto &[name, c] : p.children) {
            const std::string tag = c.name();
            if (tag == "bsdf") {
                if (bsdf) fail(c, "a second <bsdf> in one shape");
                bsdf = c;
            } else if (tag == "emitter") {
                if (emitter) fail(c, "a second <emitter> in one shape");
                emitter = c;
            } else if (tag != "texture" && tag != "medium") {
                fail(c, "a <" + tag + "> inside a <shape>: musa reads a shape's <bsdf>, area <emitter> and <medium>s");
            }
        }
        if (emitter) {
            Visit v(*this, emitter);
            Plugin e = read(emitter);
            if (e.type != "area") fail(emitter, "a shape's emitter must be \"area\", got \"" + e.type + "\"");
            json m = {{"type", "diffuse_light"}};
            m["emit"] = e.values.count("radiance") ? e.values["radiance"].first : json(1.0);
            for (auto &[name, c] : e.children) {
                if (std::string(c.name()) != "texture" || (name != "radiance" && !name.empty()))
                    fail(c, "an area emitter's nested plugin is its radiance <texture>");
                m["emit"] = writeTexture(c, at + ".emit");
            }
            note(at, emitter);
            return m;
        }
        if (bsdf) return writeBsdf(bsdf, at);
        return {{"type", "lambertian"}, {"reflectance", 0.5}};
    }

    /// A shape's interior or exterior medium (a nested <medium> or a <ref> to one).
    void writeShapeMedia(Plugin &p, json &s, const std::string &at) {
        for (auto &[name, c] : p.children) {
            if (std::string(c.name()) != "medium") continue;
            if (name != "interior" && name != "exterior")
                fail(c, "a shape's <medium> is named interior or exterior, not \"" + name + "\"");
            s[name] = mediumRef(c, at + "." + name);
        }
    }

    void writeShape(pugi::xml_node n, json &surfaces, const Transform &parent = Transform()) {
        Plugin p = read(n);
        if (p.type == "shapegroup") return;  // (drawn by the instances that refer to it)
        const Transform toWorld =
            parent * (p.transforms.count("to_world") ? transform(p.transforms["to_world"]) : Transform());
        if (p.type == "instance") {  // the shapes of a shapegroup, placed by the instance
            for (auto &[name, c] : p.transforms)
                if (name != "to_world") fail(c, "unknown transform \"" + name + "\" of an instance (expected to_world)");
            if (!p.values.empty()) fail(p.values.begin()->second.second, "an instance has no property \"" + p.values.begin()->first + "\"");
            pugi::xml_node group;
            for (auto &[name, c] : p.children) {
                Plugin g = read(c);
                if (std::string(c.name()) != "shape" || g.type != "shapegroup")
                    fail(c, "an instance refers to a <shape type=\"shapegroup\">, not a <" + std::string(c.name()) + ">");
                if (group) fail(c, "an instance refers to one shapegroup");
                group = c;
            }
            if (!group) fail(n, "an instance needs a <ref> to a shapegroup");
            Visit v(*this, group);
            for (pugi::xml_node c : group.children("shape")) {
                const std::string inner = read(c).type;
                if (inner == "shapegroup" || inner == "instance")
                    fail(c, "a shapegroup holds shapes, not shapegroups or instances");
                writeShape(c, surfaces, toWorld);
            }
            return;
        }
        for (auto &[name, c] : p.transforms)
            if (name != "to_world") fail(c, "unknown transform \"" + name + "\" of a shape (expected to_world)");
        auto flagOff = [&](const char *key) {
            if (p.values.count(key) && p.values[key].first == true)
                fail(p.values[key].second, std::string(key) + " is not supported (yet)");
            p.values.erase(key);
        };
        flagOff("flip_normals");
        auto emit = [&](json s, const Transform &xf) {
            const std::string here = "surfaces[" + std::to_string(surfaces.size()) + "]";
            note(here, n);
            s["transform"] = matrixJson(xf);
            s["material"] = shapeMaterial(p, here + ".material");
            writeShapeMedia(p, s, here);
            surfaces.push_back(std::move(s));
        };
        const std::string &t = p.type;
        auto leftover = [&](std::initializer_list<const char *> known) { onlyKnown(p, known, "shape"); };
        if (t == "obj" || t == "ply") {
            leftover({"filename", "face_normals"});
            if (!p.values.count("filename")) fail(n, "a " + t + " shape needs a filename");
            const std::string file = p.values["filename"].first.get<std::string>();
            json mesh = {{"type", "mesh"}, {"filename", resolve(n, file).string()}};
            // Mitsuba's textures have v running down the image, musa's up it; Mitsuba turns an
            // OBJ file's v over as it reads it, and a PLY file's not, so musa turns a PLY's.
            if (t == "ply") mesh["flip_v"] = true;
            emit(mesh, toWorld);
        } else if (t == "sphere") {
            leftover({"center", "radius"});
            const Vec3f c = p.values.count("center") ? toVec(p.values["center"].first) : Vec3f(0);
            const float r = p.values.count("radius") ? float(p.values["radius"].first.get<double>()) : 1.0f;
            if (!(r > 0)) fail(p.values["radius"].second, "expected a positive radius");
            emit({{"type", "sphere"}, {"radius", r}}, toWorld * Transform::translate(c));
        } else if (t == "rectangle") {
            leftover({});
            // Mitsuba's uv: ((x + 1) / 2, (y + 1) / 2), read down its images; musa's quad is the
            // same read up them. Mirrored in y (which keeps its normal), the quad's v runs
            // down it, and its images look as in Mitsuba.
            emit({{"type", "quad"}, {"size", 2}}, toWorld * Transform::scale(Vec3f(1, -1, 1)));
        } else if (t == "disk") {
            leftover({});
            emit({{"type", "disk"}, {"radius", 1}}, toWorld);
        } else if (t == "cube") {
            leftover({});
            // Mitsuba's cube spans [-1, 1]^3: six quads of size 2, normals outward.
            const struct {
                float angle;
                Vec3f axis;
            } faces[] = {{0, {1, 0, 0}}, {180, {1, 0, 0}}, {90, {1, 0, 0}}, {-90, {1, 0, 0}}, {90, {0, 1, 0}}, {-90, {0, 1, 0}}};
            json group = {{"type", "group"}, {"children", json::array()}};  // (one surface: one medium inside)
            for (const auto &f : faces)
                group["children"].push_back({{"type", "quad"}, {"size", 2},
                                             {"transform", matrixJson(Transform::rotate(f.angle, f.axis) *
                                                                      Transform::translate(Vec3f(0, 0, 1)))}});
            emit(group, toWorld);
        } else {
            fail(n, "unsupported shape type \"" + t + "\"" +
                        didYouMean(t, {"obj", "ply", "sphere", "rectangle", "disk", "cube", "instance", "shapegroup"}));
        }
    }

    void writeEmitter(pugi::xml_node n, json &doc) {
        Plugin p = read(n);
        if (p.type == "constant") {
            if (doc.contains("background")) fail(n, "a second background emitter");
            doc["background"] = p.values.count("radiance") ? p.values["radiance"].first : json(1.0);
            note("background", n);
        } else if (p.type == "point") {
            json l = {{"type", "point_light"}};
            Vec3f pos = p.values.count("position") ? toVec(p.values["position"].first) : Vec3f(0);
            if (p.transforms.count("to_world")) pos = transform(p.transforms["to_world"]).point(pos);
            l["position"] = {pos.x, pos.y, pos.z};
            l["intensity"] = p.values.count("intensity") ? p.values["intensity"].first : json(1.0);
            note("surfaces[" + std::to_string(doc["surfaces"].size()) + "]", n);
            doc["surfaces"].push_back(l);
        } else if (p.type == "envmap") {
            if (doc.contains("background")) fail(n, "a second background emitter");
            if (!p.values.count("filename")) fail(n, "an envmap needs a filename");
            json b = {{"type", "envmap"}, {"filename", resolve(n, p.values["filename"].first.get<std::string>()).string()}};
            if (p.values.count("scale")) b["scale"] = p.values["scale"].first;
            if (p.transforms.count("to_world")) b["transform"] = matrixJson(transform(p.transforms["to_world"]));
            doc["background"] = b;
            note("background", n);
        } else if (p.type == "directional") {  // along +z of to_world, or along direction
            const Transform xf = p.transforms.count("to_world") ? transform(p.transforms["to_world"]) : Transform();
            const Vec3f d = xf.vector(p.values.count("direction") ? toVec(p.values["direction"].first) : Vec3f(0, 0, 1));
            if (!(length(d) > 0)) fail(n, "a directional emitter needs a non-zero direction");
            json l = {{"type", "sun_light"}, {"direction", {d.x, d.y, d.z}}};
            l["irradiance"] = p.values.count("irradiance") ? p.values["irradiance"].first : json(1.0);
            note("surfaces[" + std::to_string(doc["surfaces"].size()) + "]", n);
            doc["surfaces"].push_back(l);
        } else if (p.type == "spot") {  // at to_world's origin, along its +z; fading linearly in angle
            const Transform xf = p.transforms.count("to_world") ? transform(p.transforms["to_world"]) : Transform();
            const Vec3f pos = xf.point(Vec3f(0)), d = xf.vector(Vec3f(0, 0, 1));
            const double cutoff = p.values.count("cutoff_angle") ? p.values["cutoff_angle"].first.get<double>() : 20;
            const double beam = p.values.count("beam_width") ? p.values["beam_width"].first.get<double>() : cutoff * 0.75;
            if (!(cutoff > 0 && cutoff <= 90) || !(beam > 0 && beam <= cutoff))
                fail(n, "expected 0 < beam_width <= cutoff_angle <= 90 degrees");
            json l = {{"type", "spot_light"}, {"position", {pos.x, pos.y, pos.z}}, {"direction", {d.x, d.y, d.z}},
                      {"cutoff_angle", cutoff}, {"cutoff_blur", (cutoff - beam) / cutoff}, {"falloff", "linear"}};
            l["intensity"] = p.values.count("intensity") ? p.values["intensity"].first : json(1.0);
            note("surfaces[" + std::to_string(doc["surfaces"].size()) + "]", n);
            doc["surfaces"].push_back(l);
        } else if (p.type == "area") {
            fail(n, "an area emitter belongs inside a <shape>");
        } else {
            fail(n, "unsupported emitter type \"" + p.type + "\"" +
                        didYouMean(p.type, {"area", "point", "constant", "envmap", "directional", "spot"}));
        }
    }

    json writeIntegrator(pugi::xml_node n) {
        Plugin p = read(n);
        json out;
        int maxDepth = p.values.count("max_depth") ? int(p.values["max_depth"].first.get<double>()) : -1;
        if (maxDepth == 0 || maxDepth < -1) fail(n, "max_depth: expected -1 (no limit) or at least 1");
        const int bounces = maxDepth < 0 ? kManyBounces : maxDepth - 1;  // Mitsuba counts vertices past the camera
        if (p.type == "path" || p.type == "volpath" || p.type == "volpathmis") {
            out = {{"type", p.type == "path" ? "path_tracer_mis" : "volpath"}, {"max_bounces", bounces}};
            if (p.values.count("rr_depth")) out["rr_depth"] = int(p.values["rr_depth"].first.get<double>());
        } else if (p.type == "direct") {
            out = {{"type", "path_tracer_mis"}, {"max_bounces", 1}};
        } else {
            fail(n, "unsupported integrator type \"" + p.type + "\"" +
                        didYouMean(p.type, {"path", "volpath", "volpathmis", "direct"}));
        }
        if (p.values.count("hide_emitters") && p.values["hide_emitters"].first == true)
            fail(p.values["hide_emitters"].second, "hide_emitters is not supported (yet)");
        return out;
    }

    void writeSensor(pugi::xml_node n, json &doc) {
        Plugin p = read(n);
        if (p.type != "perspective" && p.type != "thinlens" && p.type != "orthographic")
            fail(n, "unsupported sensor type \"" + p.type + "\"" + didYouMean(p.type, {"perspective", "thinlens", "orthographic"}));
        json medium;
        int width = 768, height = 576;
        json filter = {{"type", "gaussian"}, {"stddev", 0.5}};
        json sampler = {{"type", "independent"}, {"samples", 4}};
        for (auto &[name, c] : p.children) {
            Visit v(*this, c);
            const std::string tag = c.name();
            Plugin q = read(c);
            if (tag == "film") {
                if (q.type != "hdrfilm") fail(c, "unsupported film \"" + q.type + "\" (expected hdrfilm)");
                if (q.values.count("width")) width = int(q.values["width"].first.get<double>());
                if (q.values.count("height")) height = int(q.values["height"].first.get<double>());
                for (auto &[fn, fc] : q.children) {
                    Plugin r = read(fc);
                    if (r.type != "box" && r.type != "tent" && r.type != "gaussian")
                        fail(fc, "unsupported rfilter \"" + r.type + "\"" + didYouMean(r.type, {"box", "tent", "gaussian"}));
                    filter = {{"type", r.type}};
                    if (r.values.count("stddev")) filter["stddev"] = r.values["stddev"].first;
                    if (r.values.count("radius")) filter["radius"] = r.values["radius"].first;
                }
            } else if (tag == "sampler") {
                static const std::map<std::string, std::string> kinds = {
                    {"independent", "independent"}, {"stratified", "cmj"}, {"multijitter", "cmj"},
                    {"orthogonal", "cmj"},          {"ldsampler", "sobol"}};
                auto it = kinds.find(q.type);
                if (it == kinds.end())
                    fail(c, "unsupported sampler \"" + q.type + "\"" +
                                didYouMean(q.type, {"independent", "stratified", "multijitter", "orthogonal", "ldsampler"}));
                sampler = {{"type", it->second}, {"samples", 4}};
                if (q.values.count("sample_count")) sampler["samples"] = int(q.values["sample_count"].first.get<double>());
                if (q.values.count("seed")) sampler["seed"] = int(q.values["seed"].first.get<double>());
            } else if (tag == "medium") {
                medium = mediumRef(c, "camera.medium");
            } else {
                fail(c, "a <" + tag + "> inside the <sensor>: expected <film>, <sampler> and <medium>");
            }
        }
        if (width < 1 || height < 1) fail(n, "the film's width and height must be positive");
        const Transform toWorld = p.transforms.count("to_world") ? transform(p.transforms["to_world"]) : Transform();
        auto finish = [&](json cam) {
            if (!medium.is_null()) cam["medium"] = medium;
            doc["camera"] = cam;
            doc["sampler"] = sampler;
            note("camera", n);
            note("sampler", n);
        };
        if (p.type == "orthographic") {  // x from -1 to 1 in camera space, y as the aspect ratio makes it
            finish({{"type", "orthographic"},
                    {"height", 2.0 * height / width},
                    {"resolution", {width, height}},
                    {"filter", filter},
                    {"transform", matrixJson(toWorld * Transform::scale(Vec3f(-1, 1, -1)))}});
            return;
        }
        double fov = p.values.count("fov") ? p.values["fov"].first.get<double>() : 40;
        if (!(fov > 0 && fov < 180)) fail(n, "fov: expected degrees in (0, 180)");
        const std::string axis = p.values.count("fov_axis") ? p.values["fov_axis"].first.get<std::string>() : "x";
        const double aspect = double(width) / height, t = std::tan(fov * kPi / 360);
        double vfov;
        if (axis == "y" || (axis == "smaller" && height <= width) || (axis == "larger" && height >= width))
            vfov = fov;
        else if (axis == "x" || axis == "smaller" || axis == "larger")
            vfov = 2 * std::atan(t / aspect) * 180 / kPi;
        else if (axis == "diagonal")
            vfov = 2 * std::atan(t / std::sqrt(1 + aspect * aspect)) * 180 / kPi;
        else
            fail(p.values["fov_axis"].second, "fov_axis: expected x, y, diagonal, smaller or larger, got \"" + axis + "\"");
        // Mitsuba's camera looks along +z with +x to the left; musa's along -z with +x to the right.
        json cam = {{"type", "perspective"},
                    {"vfov", vfov},
                    {"resolution", {width, height}},
                    {"filter", filter},
                    {"transform", matrixJson(toWorld * Transform::scale(Vec3f(-1, 1, -1)))}};
        if (p.type == "thinlens") {
            cam["aperture"] = p.values.count("aperture_radius") ? p.values["aperture_radius"].first : json(0.0);
            cam["fdist"] = p.values.count("focus_distance") ? p.values["focus_distance"].first : json(0.0);
        }
        finish(cam);
    }

    /// A medium where a shape or the sensor names it: a medium with an id is written once,
    /// among the document's named "media", and named; one without is written in place.
    json mediumRef(pugi::xml_node c, const std::string &at) {
        const std::string id = c.attribute("id") ? c.attribute("id").value() : "";
        if (id.empty()) return writeMedium(c, at);
        json &media = (*doc_)["media"];
        if (!media.is_array()) media = json::array();
        for (const json &m : media)
            if (m["name"] == id) return id;
        json m = writeMedium(c, "media[" + std::to_string(media.size()) + "]");
        m["name"] = id;
        media.push_back(m);
        return id;
    }

    /// A medium: homogeneous (Mitsuba's defaults: sigma_t 1, albedo 0.75, scale 1) or
    /// heterogeneous with a gridvolume (.vol) sigma_t, whose to_world places its unit cube.
    json writeMedium(pugi::xml_node n, const std::string &at) {
        Visit v(*this, n);
        Plugin p = read(n);
        note(at, n);
        json m = json::object();
        json phase = {{"type", "isotropic"}};
        pugi::xml_node grid;
        for (auto &[name, c] : p.children) {
            const std::string tag = c.name();
            Plugin q = read(c);
            if (tag == "phase") {
                if (q.type == "hg") {
                    phase = {{"type", "hg"}, {"g", q.values.count("g") ? q.values["g"].first : json(0.8)}};
                } else if (q.type != "isotropic") {
                    fail(c, "unsupported phase function \"" + q.type + "\"" + didYouMean(q.type, {"isotropic", "hg"}));
                }
            } else if (tag == "volume" && p.type == "heterogeneous" && name == "sigma_t") {
                if (q.type != "gridvolume") fail(c, "unsupported volume \"" + q.type + "\" (expected gridvolume)");
                grid = c;
            } else {
                fail(c, "a <" + tag + "> inside a <medium>: expected a <phase>" +
                            (p.type == "heterogeneous" ? " and a <volume name=\"sigma_t\">" : ""));
            }
        }
        onlyKnown(p, {"sigma_t", "albedo", "scale", "sample_emitters"}, "medium");
        m["albedo"] = p.values.count("albedo") ? p.values["albedo"].first : json(0.75);
        m["scale"] = p.values.count("scale") ? p.values["scale"].first : json(1.0);
        m["phase_function"] = phase;
        if (p.type == "homogeneous") {
            m["type"] = "homogeneous";
            m["sigma_t"] = p.values.count("sigma_t") ? p.values["sigma_t"].first : json(1.0);
        } else if (p.type == "heterogeneous") {
            if (!grid) fail(n, "a heterogeneous medium needs a <volume type=\"gridvolume\" name=\"sigma_t\">");
            Plugin g = read(grid);
            if (!g.values.count("filename")) fail(grid, "a gridvolume needs a filename");
            const std::string file = resolve(grid, g.values["filename"].first.get<std::string>()).string();
            if (fileExtension(file) != ".vol") fail(grid, "musa reads Mitsuba's .vol grids (this is " + file + ")");
            m["type"] = "heterogeneous";
            m["filename"] = file;
            m["bounds"] = {{0, 0, 0}, {1, 1, 1}};
            if (g.transforms.count("to_world")) m["transform"] = matrixJson(transform(g.transforms["to_world"]));
        } else {
            fail(n, "unsupported medium type \"" + p.type + "\"" + didYouMean(p.type, {"homogeneous", "heterogeneous"}));
        }
        return m;
    }

    XmlParameters params_;
    SceneSource &src_;
    std::filesystem::path dir_;
    std::vector<std::unique_ptr<XmlFile>> files_;
    std::vector<pugi::xml_node> elements_;
    std::map<std::string, pugi::xml_node> ids_;
    std::set<std::string> including_;
    std::set<const void *> visiting_;
    json *doc_ = nullptr;  // the document being written (translate's)
};

}  // namespace

json translateMitsubaXml(const std::string &text, const std::string &filename, const XmlParameters &params,
                         SceneSource &src) {
    Translator t(filename, params, src);
    return t.translate(text, filename);
}

}  // namespace musa
