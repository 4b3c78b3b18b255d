#include "params/props.h"
#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include "params/names.h"

namespace musa {

std::string SceneSource::where(const JsonPath &path, bool atKey) const {
    if (!origins.empty()) {
        for (size_t n = path.size() + 1; n-- > 0;) {
            auto it = origins.find(formatJsonPath(JsonPath(path.begin(), path.begin() + ptrdiff_t(n))));
            if (it != origins.end()) return it->second;
        }
        return filename;
    }
    if (auto off = locateJsonPath(text, path, atKey)) {
        auto [line, col] = lineColumn(text, *off);
        return filename + ":" + std::to_string(line) + ":" + std::to_string(col);
    }
    return filename;
}

void SceneSource::warn(const std::string &message) {
    warnings.push_back(message);
    if (printWarnings) std::cerr << "warning: " << message << "\n";
}

std::filesystem::path SceneSource::resolve(const std::string &p) const {
    std::filesystem::path path(p);
    std::filesystem::path resolved = path.is_absolute() ? path : (dir / path).lexically_normal();
    uses(resolved.string());
    return resolved;
}

void SceneSource::uses(const std::string &resolved) const {
    if (std::find(files.begin(), files.end(), resolved) == files.end()) files.push_back(resolved);
}

std::string describeJson(const json &v) {
    if (v.is_string()) return "\"" + v.get<std::string>() + "\"";
    if (v.is_object()) return "an object";
    if (v.is_null()) return "null";
    std::string s = v.dump();
    if (v.is_array()) return s.size() > 40 ? "an array of " + std::to_string(v.size()) : s;  // short ones as written
    return s.size() > 40 ? s.substr(0, 40) + "..." : s;
}

Props::Props(const json &j, std::shared_ptr<SceneSource> src, JsonPath path)
    : j_(&j),
      src_(std::move(src)),
      path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()),
      queried_(std::make_shared<std::set<std::string>>()) {}

std::string Props::rawKey(Keys keys) const {
    for (const char *k : keys) queried_->insert(canonicalName(k));
    if (!j_->is_object()) return {};
    for (const char *k : keys) {
        std::string want = canonicalName(k);
        for (auto it = j_->begin(); it != j_->end(); ++it)
            if (canonicalName(it.key()) == want) return it.key();
    }
    return {};
}

JsonPath Props::pathOf(const std::string &rawKey) const {
    JsonPath p = path_;
    p.push_back(rawKey);
    return p;
}

bool Props::has(Keys keys) const { return !rawKey(keys).empty(); }

const json *Props::find(Keys keys) const {
    std::string k = rawKey(keys);
    if (k.empty()) return nullptr;
    used_->insert(canonicalName(k));
    return &(*j_)[k];
}

void Props::ignore(Keys keys) const {
    for (const char *k : keys) find({k});  // each key on its own, not as spellings of one
}

void Props::failAt(const JsonPath &at, const std::string &message) const {
    std::string p = formatJsonPath(at);
    throw SceneError(src_->where(at) + ": " + (p.empty() ? "" : p + ": ") + message);
}

void Props::fail(const std::string &message, Keys keys) const {
    std::string k = rawKey(keys);
    failAt(k.empty() ? path_ : pathOf(k), message);
}

void Props::warn(const std::string &message, Keys keys) const {
    std::string k = rawKey(keys);
    JsonPath at = k.empty() ? path_ : pathOf(k);
    std::string p = formatJsonPath(at);
    src_->warn(src_->where(at) + ": " + (p.empty() ? "" : p + ": ") + message);
}

std::string Props::type(const char *def) const {
    const json *t = find({"type"});
    if (!t) {
        if (def) return def;
        fail("missing \"type\"");
    }
    if (!t->is_string()) failAt(pathOf("type"), "expected a type name string, got " + describeJson(*t));
    return canonicalName(t->get<std::string>());
}

float Props::toFloat(const json &v, const JsonPath &at) const {
    const json *x = &v;
    if (v.is_array() && v.size() == 1) x = &v[0];
    if (!x->is_number()) failAt(at, "expected a number, got " + describeJson(v));
    double d = x->get<double>();
    if (!std::isfinite(d) || std::abs(d) > 3.0e38) failAt(at, "expected a finite number, got " + describeJson(v));
    return float(d);
}

float Props::getFloat(Keys keys, float def) const {
    const json *v = find(keys);
    return v ? toFloat(*v, pathOf(rawKey(keys))) : def;
}

float Props::getFloat(Keys keys) const {
    const json *v = find(keys);
    if (!v) fail(std::string("missing required \"") + *keys.begin() + "\"");
    return toFloat(*v, pathOf(rawKey(keys)));
}

float Props::getPositive(Keys keys, float def, bool allowZero) const {
    const json *v = find(keys);
    if (!v) return def;
    JsonPath at = pathOf(rawKey(keys));
    const char *what = allowZero ? "expected a non-negative number, got " : "expected a positive number, got ";
    if (!v->is_number()) failAt(at, what + describeJson(*v));
    float f = toFloat(*v, at);
    if (allowZero ? f < 0 : f <= 0) failAt(at, what + describeJson(*v));
    return f;
}

int Props::getInt(Keys keys, int def) const {
    const json *v = find(keys);
    if (!v) return def;
    JsonPath at = pathOf(rawKey(keys));
    if (!v->is_number()) failAt(at, "expected an integer, got " + describeJson(*v));
    double d = v->get<double>();
    if (!std::isfinite(d) || d != std::floor(d) || std::abs(d) > 2e9)
        failAt(at, "expected an integer, got " + describeJson(*v));
    return int(d);
}

bool Props::getBool(Keys keys, bool def) const {
    const json *v = find(keys);
    if (!v) return def;
    if (!v->is_boolean()) failAt(pathOf(rawKey(keys)), "expected true or false, got " + describeJson(*v));
    return v->get<bool>();
}

std::string Props::getString(Keys keys, const std::string &def) const {
    const json *v = find(keys);
    if (!v) return def;
    if (!v->is_string()) failAt(pathOf(rawKey(keys)), "expected a string, got " + describeJson(*v));
    return v->get<std::string>();
}

std::string Props::getChoice(Keys keys, const std::vector<std::string> &choices, const std::string &def) const {
    if (!has(keys)) return def;
    const std::string v = getString(keys, def), canon = canonicalLowerName(v);
    for (const std::string &c : choices)
        if (canonicalLowerName(c) == canon) return c;
    std::string list;
    for (size_t i = 0; i < choices.size(); ++i)
        list += (i == 0 ? "\"" : i + 1 == choices.size() ? " or \"" : ", \"") + choices[i] + "\"";
    failAt(pathOf(rawKey(keys)), "expected " + list + ", got \"" + v + "\"" + didYouMean(v, choices));
}

std::string Props::getString(Keys keys) const {
    if (!has(keys)) fail(std::string("missing required \"") + *keys.begin() + "\"");
    return getString(keys, "");
}

namespace {
template <int N>
std::array<float, N> toArray(const Props &p, const json &v, const JsonPath &at) {
    std::array<float, N> r;
    if (v.is_number() || (v.is_array() && v.size() == 1)) {
        r.fill(p.toFloat(v, at));
        return r;
    }
    if (!v.is_array() || v.size() != N)
        p.failAt(at, "expected a number or an array of " + std::to_string(N) + " numbers, got " + describeJson(v));
    for (int i = 0; i < N; ++i) {
        JsonPath ai = at;
        ai.push_back(size_t(i));
        r[i] = p.toFloat(v[i], ai);
    }
    return r;
}
}  // namespace

Vec3f Props::toVec3(const json &v, const JsonPath &at) const {
    auto a = toArray<3>(*this, v, at);
    return {a[0], a[1], a[2]};
}

Vec2f Props::getVec2(Keys keys, Vec2f def) const {
    const json *v = find(keys);
    if (!v) return def;
    auto a = toArray<2>(*this, *v, pathOf(rawKey(keys)));
    return {a[0], a[1]};
}

Vec3f Props::getVec3(Keys keys, Vec3f def) const {
    const json *v = find(keys);
    return v ? toVec3(*v, pathOf(rawKey(keys))) : def;
}

Vec3f Props::getVec3(Keys keys) const {
    if (!has(keys)) fail(std::string("missing required \"") + *keys.begin() + "\"");
    return getVec3(keys, Vec3f());
}

Color3 Props::getColor(Keys keys, Color3 def) const {
    Vec3f v = getVec3(keys, Vec3f(def.r, def.g, def.b));
    return {v.x, v.y, v.z};
}

Props Props::childAt(const std::string &key) const {
    Props c((*j_)[key], src_, pathOf(key));
    return c;
}

Props Props::child(Keys keys) const {
    const json *v = find(keys);
    if (!v) fail(std::string("missing required \"") + *keys.begin() + "\"");
    std::string k = rawKey(keys);
    if (!v->is_object()) failAt(pathOf(k), "expected an object, got " + describeJson(*v));
    return childAt(k);
}

std::vector<Props> Props::array(Keys keys) const {
    std::vector<Props> r;
    const json *v = find(keys);
    if (!v) return r;
    std::string k = rawKey(keys);
    if (!v->is_array()) failAt(pathOf(k), "expected an array, got " + describeJson(*v));
    for (size_t i = 0; i < v->size(); ++i) {
        JsonPath p = pathOf(k);
        p.push_back(i);
        r.emplace_back((*v)[i], src_, p);
    }
    return r;
}

void Props::checkUnused(const std::vector<std::string> &validKeys) const {
    if (!j_->is_object()) return;
    std::vector<std::string> known(queried_->begin(), queried_->end());
    known.insert(known.end(), validKeys.begin(), validKeys.end());
    for (auto it = j_->begin(); it != j_->end(); ++it) {
        if (used_->count(canonicalName(it.key()))) continue;
        JsonPath at = pathOf(it.key());
        std::string message = src_->where(at, true) + ": " + formatJsonPath(at) + ": unknown key \"" + it.key() + "\"";
        if (!src_->allowUnknownKeys) throw SceneError(message + didYouMeanOrList(it.key(), known));
        src_->warn(message + " ignored" + didYouMeanOrList(it.key(), known));
    }
}

Transform Props::parseTransformObject(const Props &p) const {
    if (!p.isObject()) p.fail("expected a transform object, got " + describeJson(p.raw()));
    try {
        if (const json *m = p.find({"matrix"})) {
            JsonPath at = p.pathOf("matrix");
            if (!m->is_array() || m->size() != 16)
                p.failAt(at, "expected 16 numbers (row-major 4x4), got " + describeJson(*m));
            Mat4 mat;
            for (size_t i = 0; i < 16; ++i) {
                JsonPath ai = at;
                ai.push_back(i);
                mat.m[i / 4][i % 4] = toFloat((*m)[i], ai);
            }
            if (!mat.inverse()) p.failAt(at, "matrix is singular");
            return Transform::fromMatrix(mat);
        }
        if (p.has({"from"}) || p.has({"at"}) || p.has({"to"}) || p.has({"up"})) {
            Vec3f from = p.getVec3({"from"}, Vec3f(0, 0, 1));
            Vec3f at = p.getVec3({"at"}, Vec3f(0)) + p.getVec3({"to"}, Vec3f(0));
            Vec3f up = p.getVec3({"up"}, Vec3f(0, 1, 0));
            try {
                return Transform::lookAt(from, at, up);
            } catch (const std::invalid_argument &e) {
                p.fail(e.what());
            }
        }
        if (p.has({"o"}) || p.has({"x"}) || p.has({"y"}) || p.has({"z"})) {
            Vec3f o = p.getVec3({"o"}, Vec3f(0)), x = p.getVec3({"x"}, Vec3f(1, 0, 0));
            Vec3f y = p.getVec3({"y"}, Vec3f(0, 1, 0)), z = p.getVec3({"z"}, Vec3f(0, 0, 1));
            Mat4 m = Mat4::identity();
            for (int i = 0; i < 3; ++i) {
                m.m[i][0] = x[i];
                m.m[i][1] = y[i];
                m.m[i][2] = z[i];
                m.m[i][3] = o[i];
            }
            if (!m.inverse()) p.fail("frame axes are degenerate (not linearly independent)");
            return Transform::fromMatrix(m);
        }
        // Scale, then rotate, then translate when one object holds several.
        Transform t;
        bool any = false;
        if (const json *s = p.find({"scale"})) {
            Vec3f sv = toVec3(*s, p.pathOf("scale"));
            if (sv.x == 0 || sv.y == 0 || sv.z == 0) p.failAt(p.pathOf("scale"), "scale must not be zero");
            t = Transform::scale(sv) * t;
            any = true;
        }
        if (const json *r = p.find({"rotate"})) {  // 2022: [deg, x, y, z]
            JsonPath at = p.pathOf("rotate");
            if (!r->is_array() || r->size() != 4)
                p.failAt(at, "expected [angle, x, y, z], got " + describeJson(*r));
            float a[4];
            for (size_t i = 0; i < 4; ++i) {
                JsonPath ai = at;
                ai.push_back(i);
                a[i] = toFloat((*r)[i], ai);
            }
            if (a[1] == 0 && a[2] == 0 && a[3] == 0) p.failAt(at, "rotation axis has zero length");
            t = Transform::rotate(a[0], Vec3f(a[1], a[2], a[3])) * t;
            any = true;
        }
        if (p.has({"angle"}) || p.has({"axis"})) {  // 2021: axis (default x) + angle
            Vec3f axis = p.getVec3({"axis"}, Vec3f(1, 0, 0));
            if (length(axis) == 0) p.fail("rotation axis has zero length", {"axis"});
            t = Transform::rotate(p.getFloat({"angle"}, 0), axis) * t;
            any = true;
        }
        if (const json *tr = p.find({"translate"})) {
            t = Transform::translate(toVec3(*tr, p.pathOf("translate"))) * t;
            any = true;
        }
        if (!any)
            p.fail("expected one of \"translate\", \"scale\", \"rotate\", \"axis\"/\"angle\", \"matrix\", "
                   "\"from\"/\"at\"/\"up\" or \"o\"/\"x\"/\"y\"/\"z\"");
        return t;
    } catch (const std::invalid_argument &e) {
        p.fail(e.what());
    }
}

Transform Props::getTransform(Keys keys) const {
    const json *v = find(keys);
    if (!v) return Transform();
    std::string k = rawKey(keys);
    Transform result;
    if (v->is_array()) {
        for (size_t i = 0; i < v->size(); ++i) {
            JsonPath p = pathOf(k);
            p.push_back(i);
            Props tp((*v)[i], src_, p);
            result = parseTransformObject(tp) * result;  // first listed is applied first
            tp.checkUnused();
        }
    } else {
        Props tp(*v, src_, pathOf(k));
        result = parseTransformObject(tp);
        tp.checkUnused();
    }
    return result;
}

}  // namespace musa
