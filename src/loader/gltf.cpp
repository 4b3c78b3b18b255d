// glTF 2.0 -> musa. tinygltf parses the file (and reads its buffers through the file
// callbacks below, which keep it inside its folder); this file checks every accessor
// against its buffer, walks the node tree, turns each triangle primitive into a mesh and
// each material into a darts `principled` (wrapped by a normal map and an alpha blend when
// it has them), and each KHR_lights_punctual light into a point, spot or sun light.
#include "loader/gltf.h"
// As loader/tiny_gltf.cpp compiles it: without tinygltf's image reading and writing.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include "core/image.h"
#include "core/resources.h"
#include "lights/registry.h"
#include "loader/scene_builder.h"
#include "params/json_locate.h"
#include "shapes/instanced_mesh.h"
#include "shapes/triangle_mesh.h"

namespace musa {

namespace {

namespace tg = tinygltf;
using json = nlohmann::json;

constexpr size_t kMaxFileBytes = size_t(1) << 31;  // tinygltf reads lengths as int
constexpr size_t kMaxNesting = 128;                // of the JSON (nlohmann parses recursively)
constexpr size_t kMaxElements = size_t(1) << 28;   // per accessor

/// The extensions whose meaning is read (the others are reported, or refused when the
/// file requires them).
const std::set<std::string> kSupported = {"KHR_lights_punctual", "KHR_materials_transmission", "KHR_materials_ior",
                                          "KHR_materials_emissive_strength", "KHR_texture_transform",
                                          "KHR_mesh_quantization"};

bool isGlb(const std::string &bytes) { return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0; }

uint32_t le32(const std::string &b, size_t at) {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = v << 8 | uint32_t((unsigned char)b[at + i]);
    return v;
}

/// What tinygltf's callbacks see: the folder files must stay in, and why one was refused.
struct Callbacks {
    std::filesystem::path dir;  // canonical
    std::string refused;
    std::vector<std::string> files;

    bool inside(const std::string &path) {
        std::error_code ec;
        std::filesystem::path c = std::filesystem::weakly_canonical(path, ec);
        if (ec) return false;
        std::filesystem::path rel = c.lexically_relative(dir);
        bool ok = !rel.empty() && *rel.begin() != "..";
        if (!ok && refused.empty()) refused = "refers to " + path + ", which is outside the glTF file's folder";
        return ok;
    }
    static Callbacks &of(void *p) { return *static_cast<Callbacks *>(p); }
    static bool fileExists(const std::string &path, void *p) {
        return of(p).inside(path) && std::filesystem::is_regular_file(path);
    }
    static std::string expand(const std::string &path, void *) { return path; }
    static bool read(std::vector<unsigned char> *out, std::string *err, const std::string &path, void *p) {
        Callbacks &c = of(p);
        if (!c.inside(path)) return false;
        try {
            std::string bytes = readFileBytes(path, kMaxFileBytes);
            out->assign(bytes.begin(), bytes.end());
            c.files.push_back(path);
            return true;
        } catch (const std::exception &e) {
            if (err) *err += path + ": " + e.what() + "\n";
            return false;
        }
    }
    static bool write(std::string *, const std::string &, const std::vector<unsigned char> &, void *) { return false; }
    /// Keeps an image's encoded bytes: they are decoded only if a material uses them.
    static bool keepImage(tg::Image *image, const int, std::string *, std::string *, int, int,
                          const unsigned char *bytes, int size, void *) {
        if (size < 0) return false;
        image->image.assign(bytes, bytes + size);
        image->width = image->height = -1;
        return true;
    }
};

/// A parsed glTF file, with what is needed to name places in it.
struct Document {
    std::string name;      // as the scene wrote it
    std::string resolved;  // its path
    std::string jsonText;  // the JSON (of a .glb file: its JSON chunk)
    json doc;              // the same, parsed by nlohmann (for the checks tinygltf does not make)
    tg::Model model;
    std::vector<std::string> warnings;
    std::vector<std::string> files;  // the files besides itself it read

    [[noreturn]] void fail(const JsonPath &at, const std::string &message) const {
        std::string where = name;
        if (auto offset = at.empty() ? std::nullopt : locateJsonPath(jsonText, at)) {
            auto [line, col] = lineColumn(jsonText, *offset);
            where += ":" + std::to_string(line) + ":" + std::to_string(col);
        }
        throw SceneError(where + ": " + (at.empty() ? "" : formatJsonPath(at) + ": ") + message);
    }
    void warn(const JsonPath &at, const std::string &message) {
        warnings.push_back((at.empty() ? "" : formatJsonPath(at) + ": ") + message);
    }
};

JsonPath path(std::initializer_list<JsonPathElem> e) { return JsonPath(e); }

/// A URI's %-escapes decoded ("my%20mesh.bin" -> "my mesh.bin").
std::string percentDecoded(const std::string &u) {
    std::string r;
    for (size_t i = 0; i < u.size(); ++i) {
        if (u[i] == '%' && i + 2 < u.size() && std::isxdigit((unsigned char)u[i + 1]) && std::isxdigit((unsigned char)u[i + 2])) {
            r += char(std::stoi(u.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            r += u[i];
        }
    }
    return r;
}

/// The number of bytes a base64 data: URI holds (or nothing if it is not base64).
std::optional<size_t> dataUriBytes(const std::string &u) {
    size_t comma = u.find(',');
    if (comma == std::string::npos || u.rfind(";base64", comma) == std::string::npos) return std::nullopt;
    size_t n = u.size() - comma - 1, pad = 0;
    while (pad < 2 && n > pad && u[u.size() - 1 - pad] == '=') ++pad;
    return n / 4 * 3 - (n % 4 == 0 ? pad : 0) + (n % 4 ? (n % 4) - 1 : 0);
}

/// The checks made on the JSON before tinygltf reads the file: URIs (inside the folder, no
/// scheme, present), the lengths of buffers in data: URIs, and the buffer views images are
/// read from (tinygltf reads those unchecked).
void precheck(const Document &d) {
    const json &j = d.doc;
    if (!j.is_object()) d.fail({}, "expected a JSON object at the top of a glTF file");
    auto array = [&](const char *key) -> const json * {
        auto it = j.find(key);
        if (it == j.end()) return nullptr;
        if (!it->is_array()) d.fail(path({key}), "expected an array");
        return &*it;
    };
    for (const char *key : {"buffers", "images"}) {
        const json *a = array(key);
        if (!a) continue;
        for (size_t i = 0; i < a->size(); ++i) {
            const json &e = (*a)[i];
            if (!e.is_object()) d.fail(path({key, i}), "expected an object");
            auto uri = e.find("uri");
            if (uri == e.end()) continue;
            if (!uri->is_string()) d.fail(path({key, i, "uri"}), "expected a string");
            const std::string u = uri->get<std::string>();
            if (u.rfind("data:", 0) == 0) {
                auto len = e.find("byteLength");
                auto held = dataUriBytes(u);
                if (std::string(key) == "buffers" && held && len != e.end() && len->is_number_unsigned() &&
                    len->get<unsigned long long>() != *held)
                    d.fail(path({key, i}), "byteLength is " + std::to_string(len->get<unsigned long long>()) +
                                               ", but its data: URI holds " + std::to_string(*held) + " bytes");
                continue;
            }
            size_t colon = u.find(':'), slash = u.find('/');
            if (!u.empty() && (u[0] == '/' || u[0] == '\\'))
                d.fail(path({key, i, "uri"}), "an absolute path is refused: files must lie in the glTF file's folder");
            if (colon != std::string::npos && (slash == std::string::npos || colon < slash))
                d.fail(path({key, i, "uri"}), "\"" + u.substr(0, colon) +
                                                   ":\" URIs are refused: only data: URIs and relative paths inside "
                                                   "the glTF file's folder are read");
            std::filesystem::path rel = std::filesystem::path(u).lexically_normal();
            if (!rel.empty() && *rel.begin() == "..")
                d.fail(path({key, i, "uri"}), "\"" + u + "\" climbs out of the glTF file's folder, which is refused");
            const std::filesystem::path dir = std::filesystem::absolute(d.resolved).parent_path();
            if (!std::filesystem::is_regular_file(dir / u) && !std::filesystem::is_regular_file(dir / percentDecoded(u)))
                d.fail(path({key, i, "uri"}), "file \"" + u + "\" not found (looked for " + (dir / u).lexically_normal().string() + ")");
        }
    }
    const json *buffers = array("buffers"), *views = array("bufferViews"), *images = array("images");
    auto number = [&](const json &o, const char *key, const JsonPath &at, double fallback) {
        auto it = o.find(key);
        if (it == o.end()) return fallback;
        if (!it->is_number()) d.fail(at, std::string("expected a number for \"") + key + "\"");
        return it->get<double>();
    };
    if (!images) return;
    for (size_t i = 0; i < images->size(); ++i) {
        auto bv = (*images)[i].find("bufferView");
        if (bv == (*images)[i].end()) continue;
        JsonPath at = path({"images", i, "bufferView"});
        if (!bv->is_number_integer() || !views || *bv < 0 || size_t(bv->get<long long>()) >= views->size())
            d.fail(at, "expected the index of a buffer view");
        const json &v = (*views)[bv->get<size_t>()];
        JsonPath vat = path({"bufferViews", bv->get<size_t>()});
        if (!v.is_object()) d.fail(vat, "expected an object");
        double b = number(v, "buffer", vat, -1), off = number(v, "byteOffset", vat, 0), len = number(v, "byteLength", vat, 0);
        if (!(b >= 0) || !buffers || b >= double(buffers->size()) || b != std::floor(b))
            d.fail(vat, "expected \"buffer\" to be the index of a buffer");
        const json &buf = (*buffers)[size_t(b)];
        double blen = number(buf, "byteLength", path({"buffers", size_t(b)}), 0);
        if (!(len >= 1) || !(off >= 0) || !(off + len <= blen))
            d.fail(vat, "the image's bytes [" + std::to_string((long long)off) + ", " +
                            std::to_string((long long)(off + len)) + ") are not inside buffer " +
                            std::to_string((long long)b) + " (" + std::to_string((long long)blen) + " bytes)");
    }
}

/// Parses a glTF file (its bytes), reading its buffers and images from its folder.
std::shared_ptr<Document> readGltf(const std::string &bytes, const std::string &name, const std::string &resolved) {
    auto d = std::make_shared<Document>();
    d->name = name;
    d->resolved = resolved;
    if (bytes.size() > kMaxFileBytes) d->fail({}, "the file is larger than 2 GiB");
    const bool glb = isGlb(bytes);
    if (glb) {
        if (bytes.size() < 20) d->fail({}, "a .glb file's header is truncated");
        if (le32(bytes, 4) != 2) d->fail({}, "glTF binary version " + std::to_string(le32(bytes, 4)) + " (expected 2)");
        uint32_t total = le32(bytes, 8), len = le32(bytes, 12), type = le32(bytes, 16);
        if (total > bytes.size())
            d->fail({}, "the header says the file has " + std::to_string(total) + " bytes, but it has " +
                            std::to_string(bytes.size()));
        if (type != 0x4E4F534Au) d->fail({}, "the first chunk of a .glb file must be its JSON");
        if (size_t(len) + 20 > total) d->fail({}, "the JSON chunk's length runs past the end of the file");
        d->jsonText = bytes.substr(20, len);
    } else {
        d->jsonText = bytes;
    }
    if (auto at = findNestingDeeperThan(d->jsonText, kMaxNesting)) {
        auto [line, col] = lineColumn(d->jsonText, *at);
        throw SceneError(name + ":" + std::to_string(line) + ":" + std::to_string(col) + ": nested more than " +
                         std::to_string(kMaxNesting) + " levels deep");
    }
    try {
        d->doc = json::parse(d->jsonText);
    } catch (const json::parse_error &e) {
        std::string what = e.what();
        if (auto p = what.find("parse error"); p != std::string::npos) what = what.substr(p);
        auto [line, col] = lineColumn(d->jsonText, std::min(d->jsonText.size(), size_t(e.byte ? e.byte - 1 : 0)));
        throw SceneError(name + ":" + std::to_string(line) + ":" + std::to_string(col) + ": not valid JSON: " + what);
    }
    precheck(*d);

    Callbacks cb;
    std::error_code ec;
    cb.dir = std::filesystem::weakly_canonical(std::filesystem::absolute(resolved).parent_path(), ec);
    tg::TinyGLTF loader;
    loader.SetImageLoader(&Callbacks::keepImage, &cb);
    loader.SetFsCallbacks({&Callbacks::fileExists, &Callbacks::expand, &Callbacks::read, &Callbacks::write, &cb});
    std::string err, warn;
    const std::string base = cb.dir.string();
    bool ok = glb ? loader.LoadBinaryFromMemory(&d->model, &err, &warn,
                                                reinterpret_cast<const unsigned char *>(bytes.data()),
                                                unsigned(bytes.size()), base)
                  : loader.LoadASCIIFromString(&d->model, &err, &warn, bytes.data(), unsigned(bytes.size()), base);
    d->files = cb.files;
    auto firstLine = [](std::string s) {
        while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
        if (auto nl = s.find('\n'); nl != std::string::npos) s = s.substr(0, nl);
        if (s.size() > 240) s = s.substr(0, 240) + "...";
        return s;
    };
    if (!cb.refused.empty()) d->fail({}, cb.refused);
    if (!ok) d->fail({}, "cannot read the glTF file: " + firstLine(err.empty() ? warn : err));
    for (size_t i = 0; i < d->model.images.size(); ++i) {
        const tg::Image &im = d->model.images[i];
        if (im.image.empty())
            d->fail(path({"images", i}), im.uri.empty() ? "the image has no data"
                                                         : "image file \"" + im.uri + "\" not found (or empty)");
    }
    for (const std::string &e : d->model.extensionsRequired)
        if (!kSupported.count(e)) d->fail(path({"extensionsRequired"}), "the file requires extension " + e + ", which musa does not read");
    for (const std::string &e : d->model.extensionsUsed)
        if (!kSupported.count(e)) d->warn({}, "extension " + e + " is not read (the file renders without it)");
    return d;
}

// --- Accessors --------------------------------------------------------------------------

/// An accessor's elements, checked to lie inside their buffer: element i, component c is
/// at base + i * stride + c * size (or 0 everywhere when the accessor has no buffer view).
struct Elements {
    const unsigned char *base = nullptr;
    size_t stride = 0, count = 0;
    int components = 0, componentType = 0, size = 0;
    bool normalized = false;

    double component(size_t i, int c) const {
        if (!base) return 0;
        const unsigned char *p = base + i * stride + size_t(c) * size;
        auto get = [&](auto v) {
            std::memcpy(&v, p, sizeof v);
            return v;
        };
        switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return get(float());
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? get(uint8_t()) / 255.0 : get(uint8_t());
        case TINYGLTF_COMPONENT_TYPE_BYTE: return normalized ? std::max(get(int8_t()) / 127.0, -1.0) : get(int8_t());
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return normalized ? get(uint16_t()) / 65535.0 : get(uint16_t());
        case TINYGLTF_COMPONENT_TYPE_SHORT: return normalized ? std::max(get(int16_t()) / 32767.0, -1.0) : get(int16_t());
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return get(uint32_t());
        }
        return 0;
    }
};

const char *typeName(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR: return "SCALAR";
    case TINYGLTF_TYPE_VEC2: return "VEC2";
    case TINYGLTF_TYPE_VEC3: return "VEC3";
    case TINYGLTF_TYPE_VEC4: return "VEC4";
    }
    return "a matrix";
}

/// Accessor `index` (named at `at`), of one of `types` (TINYGLTF_TYPE_*), checked.
Elements elements(const Document &d, int index, const JsonPath &at, std::initializer_list<int> types) {
    const tg::Model &m = d.model;
    if (index < 0 || size_t(index) >= m.accessors.size()) d.fail(at, "expected the index of an accessor");
    const tg::Accessor &a = m.accessors[size_t(index)];
    JsonPath aat = path({"accessors", size_t(index)});
    if (a.sparse.isSparse) d.fail(aat, "sparse accessors are not supported");
    if (std::find(types.begin(), types.end(), a.type) == types.end()) {
        std::string want;
        for (int t : types) want += std::string(want.empty() ? "" : " or ") + typeName(t);
        d.fail(aat, std::string("expected an accessor of type ") + want + ", got " + typeName(a.type));
    }
    Elements e;
    e.components = tg::GetNumComponentsInType(uint32_t(a.type));
    e.size = tg::GetComponentSizeInBytes(uint32_t(a.componentType));
    if (e.size <= 0 || a.componentType == TINYGLTF_COMPONENT_TYPE_DOUBLE)
        d.fail(aat, "unknown componentType " + std::to_string(a.componentType));
    e.componentType = a.componentType;
    e.normalized = a.normalized;
    e.count = a.count;
    if (a.count > kMaxElements) d.fail(aat, "more than 2^28 elements (" + std::to_string(a.count) + ")");
    const size_t elementBytes = size_t(e.components) * size_t(e.size);
    if (a.bufferView < 0) return e;  // zeros (glTF 2.0, accessor.bufferView)
    if (size_t(a.bufferView) >= m.bufferViews.size()) d.fail(aat, "expected \"bufferView\" to be the index of a buffer view");
    const tg::BufferView &v = m.bufferViews[size_t(a.bufferView)];
    JsonPath vat = path({"bufferViews", size_t(a.bufferView)});
    if (v.buffer < 0 || size_t(v.buffer) >= m.buffers.size()) d.fail(vat, "expected \"buffer\" to be the index of a buffer");
    const std::vector<unsigned char> &buf = m.buffers[size_t(v.buffer)].data;
    if (v.byteOffset > buf.size() || v.byteLength > buf.size() - v.byteOffset)
        d.fail(vat, "the view [" + std::to_string(v.byteOffset) + ", +" + std::to_string(v.byteLength) +
                        ") runs past the end of buffer " + std::to_string(v.buffer) + " (" + std::to_string(buf.size()) +
                        " bytes)");
    e.stride = v.byteStride ? v.byteStride : elementBytes;
    if (e.stride < elementBytes) d.fail(vat, "byteStride " + std::to_string(v.byteStride) + " is less than an element's " +
                                                 std::to_string(elementBytes) + " bytes");
    if (a.count > 0) {
        if (a.byteOffset > v.byteLength || (v.byteLength - a.byteOffset) < elementBytes ||
            (a.count - 1) > (v.byteLength - a.byteOffset - elementBytes) / e.stride)
            d.fail(aat, std::to_string(a.count) + " elements of " + std::to_string(elementBytes) + " bytes from byte " +
                            std::to_string(a.byteOffset) + " run past the end of buffer view " +
                            std::to_string(a.bufferView) + " (" + std::to_string(v.byteLength) + " bytes)");
    }
    e.base = buf.data() + v.byteOffset + a.byteOffset;
    return e;
}

// --- Nodes ------------------------------------------------------------------------------

Mat4 nodeMatrix(const Document &d, const tg::Node &n, size_t index) {
    Mat4 r = Mat4::identity();
    JsonPath at = path({"nodes", index});
    if (!n.matrix.empty()) {
        if (n.matrix.size() != 16) d.fail(at, "expected \"matrix\" to have 16 numbers");
        for (int row = 0; row < 4; ++row)
            for (int col = 0; col < 4; ++col) r.m[row][col] = float(n.matrix[size_t(col * 4 + row)]);  // column-major
        return r;
    }
    if (!n.translation.empty() && n.translation.size() != 3) d.fail(at, "expected \"translation\" to have 3 numbers");
    if (!n.rotation.empty() && n.rotation.size() != 4) d.fail(at, "expected \"rotation\" to have 4 numbers");
    if (!n.scale.empty() && n.scale.size() != 3) d.fail(at, "expected \"scale\" to have 3 numbers");
    double x = 0, y = 0, z = 0, w = 1;
    if (!n.rotation.empty()) {
        x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
        double l = std::sqrt(x * x + y * y + z * z + w * w);
        if (!(l > 0) || !std::isfinite(l)) d.fail(at, "\"rotation\" is not a unit quaternion");
        x /= l, y /= l, z /= l, w /= l;
    }
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                            {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                            {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    for (int row = 0; row < 3; ++row) {
        for (int col = 0; col < 3; ++col) r.m[row][col] = float(R[row][col] * (n.scale.empty() ? 1 : n.scale[col]));
        r.m[row][3] = n.translation.empty() ? 0 : float(n.translation[row]);
    }
    return r;
}

/// What the node tree places: meshes, cameras and lights, each with its world matrix.
struct Placed {
    int index;  // of the mesh, camera or light
    size_t node;
    Mat4 toWorld;
};
struct Placements {
    std::vector<Placed> meshes, cameras, lights;
};

Placements walkNodes(const Document &d, int sceneIndex, const JsonPath &sceneAt) {
    const tg::Model &m = d.model;
    std::vector<int> roots;
    int s = sceneIndex >= 0 ? sceneIndex : m.defaultScene;
    if (s < 0 && !m.scenes.empty()) s = 0;
    if (s >= 0) {
        if (size_t(s) >= m.scenes.size())
            throw SceneError((sceneAt.empty() ? d.name : formatJsonPath(sceneAt)) + ": the glTF file has no scene " +
                             std::to_string(s) + " (it has " + std::to_string(m.scenes.size()) + ")");
        roots = m.scenes[size_t(s)].nodes;
    } else {  // no scenes: every node that is nobody's child
        std::vector<bool> child(m.nodes.size());
        for (const tg::Node &n : m.nodes)
            for (int c : n.children)
                if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
        for (size_t i = 0; i < m.nodes.size(); ++i)
            if (!child[i]) roots.push_back(int(i));
    }
    Placements out;
    std::vector<bool> onPath(m.nodes.size());
    auto visit = [&](auto &&self, int i, const Mat4 &parent, const JsonPath &at) -> void {
        if (i < 0 || size_t(i) >= m.nodes.size()) d.fail(at, "expected the index of a node");
        if (onPath[size_t(i)]) d.fail(at, "node " + std::to_string(i) + " is its own ancestor (the node tree has a cycle)");
        onPath[size_t(i)] = true;
        const tg::Node &n = m.nodes[size_t(i)];
        Mat4 world = parent * nodeMatrix(d, n, size_t(i));
        if (n.mesh >= 0) out.meshes.push_back({n.mesh, size_t(i), world});
        if (n.camera >= 0) out.cameras.push_back({n.camera, size_t(i), world});
        auto ext = n.extensions.find("KHR_lights_punctual");
        if (ext != n.extensions.end() && ext->second.Has("light")) {
            const tg::Value &l = ext->second.Get("light");
            if (!l.IsInt()) d.fail(path({"nodes", size_t(i), "extensions"}), "expected the index of a light");
            out.lights.push_back({l.Get<int>(), size_t(i), world});
        }
        for (size_t c = 0; c < n.children.size(); ++c) self(self, n.children[c], world, path({"nodes", size_t(i), "children", c}));
        onPath[size_t(i)] = false;
    };
    for (size_t r = 0; r < roots.size(); ++r) visit(visit, roots[r], Mat4::identity(), path({"scenes", size_t(std::max(s, 0)), "nodes", r}));
    return out;
}

// --- Meshes -----------------------------------------------------------------------------

/// One triangle primitive's mesh, in its mesh's space.
MeshData readPrimitive(const Document &d, size_t meshIndex, size_t primIndex, bool &skipped) {
    const tg::Primitive &pr = d.model.meshes[meshIndex].primitives[primIndex];
    JsonPath at = path({"meshes", meshIndex, "primitives", primIndex});
    const int mode = pr.mode < 0 ? TINYGLTF_MODE_TRIANGLES : pr.mode;
    skipped = false;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        skipped = true;  // points and lines have no area
        return {};
    }
    auto attr = [&](const char *name) { auto it = pr.attributes.find(name); return it == pr.attributes.end() ? -1 : it->second; };
    auto attrAt = [&](const char *name) { JsonPath a = at; a.push_back("attributes"); a.push_back(name); return a; };
    if (attr("POSITION") < 0) d.fail(at, "a primitive needs a POSITION attribute");
    MeshData md;
    Elements pos = elements(d, attr("POSITION"), attrAt("POSITION"), {TINYGLTF_TYPE_VEC3});
    const size_t n = pos.count;
    md.positions.resize(n);
    for (size_t i = 0; i < n; ++i) md.positions[i] = Vec3f(float(pos.component(i, 0)), float(pos.component(i, 1)), float(pos.component(i, 2)));
    auto sameCount = [&](const Elements &e, const char *name) {
        if (e.count != n)
            d.fail(attrAt(name), std::string(name) + " has " + std::to_string(e.count) + " elements, POSITION " + std::to_string(n));
    };
    if (attr("NORMAL") >= 0) {
        Elements e = elements(d, attr("NORMAL"), attrAt("NORMAL"), {TINYGLTF_TYPE_VEC3});
        sameCount(e, "NORMAL");
        md.normals.resize(n);
        for (size_t i = 0; i < n; ++i) md.normals[i] = Vec3f(float(e.component(i, 0)), float(e.component(i, 1)), float(e.component(i, 2)));
    }
    if (attr("TEXCOORD_0") >= 0) {
        Elements e = elements(d, attr("TEXCOORD_0"), attrAt("TEXCOORD_0"), {TINYGLTF_TYPE_VEC2});
        sameCount(e, "TEXCOORD_0");
        md.uvs.resize(n);
        // glTF's v runs down the image, musa's up it.
        for (size_t i = 0; i < n; ++i) md.uvs[i] = Vec2f(float(e.component(i, 0)), 1 - float(e.component(i, 1)));
    }
    if (attr("TANGENT") >= 0 && !md.normals.empty()) {
        Elements e = elements(d, attr("TANGENT"), attrAt("TANGENT"), {TINYGLTF_TYPE_VEC4});
        sameCount(e, "TANGENT");
        md.tangents.resize(n);
        for (size_t i = 0; i < n; ++i) md.tangents[i] = Vec3f(float(e.component(i, 0)), float(e.component(i, 1)), float(e.component(i, 2)));
    }
    if (attr("COLOR_0") >= 0) {
        Elements e = elements(d, attr("COLOR_0"), attrAt("COLOR_0"), {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4});
        sameCount(e, "COLOR_0");
        md.colors.resize(n);
        for (size_t i = 0; i < n; ++i) md.colors[i] = Color3(float(e.component(i, 0)), float(e.component(i, 1)), float(e.component(i, 2)));
    }
    std::vector<uint32_t> idx;
    if (pr.indices >= 0) {
        JsonPath iat = at;
        iat.push_back("indices");
        Elements e = elements(d, pr.indices, iat, {TINYGLTF_TYPE_SCALAR});
        if (e.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && e.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            e.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            d.fail(path({"accessors", size_t(pr.indices)}), "indices must be unsigned bytes, shorts or ints");
        idx.resize(e.count);
        for (size_t i = 0; i < e.count; ++i) {
            double v = e.component(i, 0);
            if (!(v < double(n)))
                d.fail(iat, "index " + std::to_string((long long)v) + " (element " + std::to_string(i) + ") is not below the " +
                                std::to_string(n) + " vertices");
            idx[i] = uint32_t(v);
        }
    } else {
        idx.resize(n);
        for (size_t i = 0; i < n; ++i) idx[i] = uint32_t(i);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (idx.size() % 3) d.fail(at, std::to_string(idx.size()) + " indices are not a whole number of triangles");
        md.indices = std::move(idx);
    } else {
        for (size_t i = 2; i < idx.size(); ++i) {
            uint32_t a = idx[i - 2], b = idx[i - 1], c = idx[i];
            if (mode == TINYGLTF_MODE_TRIANGLE_FAN) a = idx[0];
            else if (i % 2) std::swap(a, b);  // a strip's every other triangle turns the other way
            md.indices.insert(md.indices.end(), {a, b, c});
        }
    }
    return md;
}

/// The bounds of mesh `meshIndex` placed by `toWorld`: its POSITION accessors' min and max
/// when they are given (glTF requires them), else their points.
Bounds3 meshBounds(const Document &d, int meshIndex, const Mat4 &toWorld) {
    Bounds3 b;
    const tg::Mesh &mesh = d.model.meshes[size_t(meshIndex)];
    Transform xf(toWorld, Mat4::identity());  // (points only: the inverse is not used)
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        auto it = mesh.primitives[p].attributes.find("POSITION");
        if (it == mesh.primitives[p].attributes.end() || it->second < 0 || size_t(it->second) >= d.model.accessors.size()) continue;
        const tg::Accessor &a = d.model.accessors[size_t(it->second)];
        if (a.minValues.size() == 3 && a.maxValues.size() == 3) {
            for (int c = 0; c < 8; ++c)
                b.expand(xf.point(Vec3f(float(c & 1 ? a.maxValues[0] : a.minValues[0]), float(c & 2 ? a.maxValues[1] : a.minValues[1]),
                                        float(c & 4 ? a.maxValues[2] : a.minValues[2]))));
        } else {
            JsonPath at = path({"meshes", size_t(meshIndex), "primitives", p, "attributes", "POSITION"});
            Elements e = elements(d, it->second, at, {TINYGLTF_TYPE_VEC3});
            for (size_t i = 0; i < e.count; ++i)
                b.expand(xf.point(Vec3f(float(e.component(i, 0)), float(e.component(i, 1)), float(e.component(i, 2)))));
        }
    }
    return b;
}

// --- Materials --------------------------------------------------------------------------

/// Turns a file's materials and textures into darts JSON, providing their images to the
/// scene builder under names of their own ("<file>#images[3].srgb").
class MaterialWriter {
public:
    MaterialWriter(const Document &d, SceneBuilder &ctx) : d_(d), ctx_(ctx) {}

    /// The darts material of glTF material `index` (-1: glTF's default material), on a
    /// primitive with vertex colours or not.
    json material(int index, bool vertexColors) {
        tg::Material defaults;
        const tg::Material &m = index >= 0 ? d_.model.materials.at(size_t(index)) : defaults;
        JsonPath at = index >= 0 ? path({"materials", size_t(index)}) : JsonPath{};
        const tg::PbrMetallicRoughness &pbr = m.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() != 4) d_.fail(at, "expected \"baseColorFactor\" to have 4 numbers");
        json q = {{"type", "principled"}};
        Color3 baseFactor(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2]));
        json base = toJson(baseFactor);
        if (pbr.baseColorTexture.index >= 0)
            base = {{"type", "scale"}, {"tex", texture(pbr.baseColorTexture, "srgb", 1, at)}, {"scale", toJson(baseFactor)}};
        if (vertexColors) base = {{"type", "scale"}, {"tex", base}, {"scale", {{"type", "vertex_color"}, {"default", 1}}}};
        q["base_color"] = base;
        q["metallic"] = float(pbr.metallicFactor);
        q["roughness"] = float(pbr.roughnessFactor);
        if (pbr.metallicRoughnessTexture.index >= 0) {
            q["metallic"] = texture(pbr.metallicRoughnessTexture, "b", float(pbr.metallicFactor), at);
            q["roughness"] = texture(pbr.metallicRoughnessTexture, "g", float(pbr.roughnessFactor), at);
        }
        // KHR_materials_ior and KHR_materials_transmission.
        if (const tg::Value *e = extension(m, "KHR_materials_ior")) {
            double ior = number(*e, "ior", 1.5);
            if (!(ior >= 1) || !(ior < 10)) d_.fail(at, "KHR_materials_ior: expected an ior in [1, 10)");
            q["eta"] = float(std::max(ior, 1.0001));  // (1 is glTF's "no specular"; principled needs eta > 1)
        }
        if (const tg::Value *e = extension(m, "KHR_materials_transmission")) {
            float f = float(number(*e, "transmissionFactor", 0));
            q["spec_trans"] = f;
            if (e->Has("transmissionTexture")) q["spec_trans"] = texture(textureInfo(e->Get("transmissionTexture"), at), "r", f, at);
        }
        // Emission: emissiveFactor times emissiveTexture, times KHR_materials_emissive_strength.
        float strength = 1;
        if (const tg::Value *e = extension(m, "KHR_materials_emissive_strength")) strength = float(number(*e, "emissiveStrength", 1));
        if (!m.emissiveFactor.empty() && m.emissiveFactor.size() != 3) d_.fail(at, "expected \"emissiveFactor\" to have 3 numbers");
        Color3 emissive = m.emissiveFactor.empty() ? Color3(0)
                                                   : Color3(float(m.emissiveFactor[0]), float(m.emissiveFactor[1]),
                                                            float(m.emissiveFactor[2])) * strength;
        if (emissive.maxComponent() > 0) {
            q["emission"] = toJson(emissive);
            if (m.emissiveTexture.index >= 0)
                q["emission"] = {{"type", "scale"}, {"tex", texture(m.emissiveTexture, "srgb", 1, at)}, {"scale", toJson(emissive)}};
        }
        for (const char *ext : {"KHR_materials_clearcoat", "KHR_materials_sheen", "KHR_materials_specular",
                                "KHR_materials_volume", "KHR_materials_unlit", "KHR_materials_iridescence"})
            if (m.extensions.count(ext)) warnOnce(at, std::string(ext) + " is not read");
        json out = q;
        if (m.normalTexture.index >= 0) {
            tg::TextureInfo info;
            info.index = m.normalTexture.index;
            info.texCoord = m.normalTexture.texCoord;
            info.extensions = m.normalTexture.extensions;
            out = {{"type", "normal_map"}, {"normals", texture(info, "linear", 1, at)},
                   {"strength", float(std::abs(m.normalTexture.scale))}, {"nested", out}};
        }
        if (m.occlusionTexture.index >= 0) warnOnce(at, "occlusionTexture is not read (a path tracer finds occlusion itself)");
        // Alpha: a blend of a pass-through surface and the material, by the alpha (MASK: 0 or
        // 1 at alphaCutoff).
        if (m.alphaMode == "MASK" || m.alphaMode == "BLEND") {
            const float a = float(pbr.baseColorFactor[3]);
            json alpha = a;
            if (pbr.baseColorTexture.index >= 0) alpha = texture(pbr.baseColorTexture, "alpha", a, at);
            const bool mask = m.alphaMode == "MASK";
            if (mask) alpha = {{"type", "mix"}, {"a", 0}, {"b", 1}, {"amount", alpha}, {"threshold", float(m.alphaCutoff)}, {"softness", 0}};
            const bool constant = alpha.is_number();
            const float value = constant ? alpha.get<float>() : 0;
            if (mask && pbr.baseColorTexture.index < 0) {
                if (a < m.alphaCutoff) out = {{"type", "transparent"}};
            } else if (!constant || value < 1) {
                out = {{"type", "blend"}, {"a", {{"type", "transparent"}}}, {"b", out}, {"amount", alpha}};
            }
        } else if (m.alphaMode != "OPAQUE") {
            d_.fail(at, "unknown alphaMode \"" + m.alphaMode + "\" (expected OPAQUE, MASK or BLEND)");
        }
        return out;
    }

private:
    static json toJson(Color3 c) { return json::array({c.r, c.g, c.b}); }
    static const tg::Value *extension(const tg::Material &m, const char *name) {
        auto it = m.extensions.find(name);
        return it == m.extensions.end() || !it->second.IsObject() ? nullptr : &it->second;
    }
    static double number(const tg::Value &v, const char *key, double fallback) {
        if (!v.Has(key)) return fallback;
        const tg::Value &x = v.Get(key);
        return x.IsNumber() ? x.GetNumberAsDouble() : fallback;
    }
    tg::TextureInfo textureInfo(const tg::Value &v, const JsonPath &at) const {
        tg::TextureInfo info;
        if (!v.IsObject() || !v.Has("index") || !v.Get("index").IsInt()) d_.fail(at, "expected a texture reference with an index");
        info.index = v.Get("index").Get<int>();
        if (v.Has("texCoord") && v.Get("texCoord").IsInt()) info.texCoord = v.Get("texCoord").Get<int>();
        return info;
    }
    void warnOnce(const JsonPath &at, const std::string &message) {
        if (warned_.insert(message).second) const_cast<Document &>(d_).warn(at, message);
    }

    /// An image texture of glTF texture `info` in the form `variant` (srgb: the colour,
    /// decoded from sRGB; linear: the colour as stored; r, g, b: one channel as grey;
    /// alpha), scaled by `scale`.
    json texture(const tg::TextureInfo &info, const std::string &variant, float scale, const JsonPath &at) {
        const tg::Model &m = d_.model;
        if (info.index < 0 || size_t(info.index) >= m.textures.size()) d_.fail(at, "refers to texture " + std::to_string(info.index) + ", which the file does not have");
        const tg::Texture &t = m.textures[size_t(info.index)];
        JsonPath tat = path({"textures", size_t(info.index)});
        if (t.source < 0 || size_t(t.source) >= m.images.size())
            d_.fail(tat, "the texture has no image musa can read (only PNG and JPEG images are read)");
        int texCoord = info.texCoord;
        json out = {{"type", "image"}, {"filename", image(size_t(t.source), variant)}, {"raw", true}};
        if (scale != 1) out["scale"] = scale;
        if (t.sampler >= 0) {
            if (size_t(t.sampler) >= m.samplers.size()) d_.fail(tat, "refers to sampler " + std::to_string(t.sampler) + ", which the file does not have");
            const tg::Sampler &s = m.samplers[size_t(t.sampler)];
            auto wrap = [&](int w) -> const char * {
                if (w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return "clamp";
                if (w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return "mirror";
                return "repeat";
            };
            out["wrap_mode_x"] = wrap(s.wrapS);
            out["wrap_mode_y"] = wrap(s.wrapT);
            if (s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) out["interpolation"] = "closest";
        }
        auto tt = info.extensions.find("KHR_texture_transform");
        if (tt != info.extensions.end() && tt->second.IsObject()) {
            const tg::Value &v = tt->second;
            auto pair = [&](const char *key, double fallback, int c) {
                if (!v.Has(key) || !v.Get(key).IsArray() || v.Get(key).ArrayLen() != 2) return fallback;
                const tg::Value &x = v.Get(key).Get(c);
                return x.IsNumber() ? x.GetNumberAsDouble() : fallback;
            };
            double ox = pair("offset", 0, 0), oy = pair("offset", 0, 1), sx = pair("scale", 1, 0), sy = pair("scale", 1, 1);
            double r = number(v, "rotation", 0);
            if (v.Has("texCoord") && v.Get("texCoord").IsInt()) texCoord = v.Get("texCoord").Get<int>();
            // glTF looks up uv' = T R S uv in its own uv space (v down the image); musa's v is
            // 1 - v, and its placement P is what lookups invert: P = (F M F)^-1, F flipping v.
            Mat4 M = Mat4::identity(), F = Mat4::identity();
            M.m[0][0] = float(std::cos(r) * sx), M.m[0][1] = float(-std::sin(r) * sy), M.m[0][3] = float(ox);
            M.m[1][0] = float(std::sin(r) * sx), M.m[1][1] = float(std::cos(r) * sy), M.m[1][3] = float(oy);
            F.m[1][1] = -1, F.m[1][3] = 1;
            auto inv = (F * M * F).inverse();
            if (!inv) d_.fail(tat, "KHR_texture_transform: the transform is singular (a scale of 0)");
            json matrix = json::array();
            for (int row = 0; row < 4; ++row)
                for (int col = 0; col < 4; ++col) matrix.push_back(inv->m[row][col]);
            out["transform"] = {{"matrix", matrix}};
        }
        if (texCoord != 0) warnOnce(tat, "TEXCOORD_" + std::to_string(texCoord) + " is read as TEXCOORD_0 (musa keeps one set of texture coordinates)");
        return out;
    }

    /// The name under which image `i` in form `variant` is provided (decoded on first use).
    std::string image(size_t i, const std::string &variant) {
        std::string name = d_.resolved + "#images[" + std::to_string(i) + "]." + variant;
        if (provided_.insert(name).second) {
            const tg::Image &im = d_.model.images[i];
            std::shared_ptr<Image> &rgb = rgb_[i];
            std::shared_ptr<Image> &alpha = alpha_[i];
            if (!rgb) {
                const std::string bytes(im.image.begin(), im.image.end());
                rgb = std::make_shared<Image>();
                alpha = std::make_shared<Image>();
                try {
                    *rgb = Image::decodeWithAlpha(bytes, /*raw=*/true, *alpha);
                } catch (const std::exception &e) {
                    d_.fail(path({"images", i}), std::string("cannot decode the image: ") + e.what());
                }
            }
            std::shared_ptr<const Image> made = rgb;
            if (variant == "alpha") {
                made = alpha;
            } else if (variant == "srgb") {
                auto c = std::make_shared<Image>(*rgb);
                for (Color3 &p : c->pixels()) p = srgbToLinear(p);
                made = c;
            } else if (variant == "r" || variant == "g" || variant == "b") {
                auto c = std::make_shared<Image>(*rgb);
                for (Color3 &p : c->pixels()) p = Color3(variant == "r" ? p.r : variant == "g" ? p.g : p.b);
                made = c;
            }
            ctx_.provideImage(name, true, made);
        }
        return name;
    }

    const Document &d_;
    SceneBuilder &ctx_;
    std::set<std::string> provided_, warned_;
    std::map<size_t, std::shared_ptr<Image>> rgb_, alpha_;
};

// --- Lights and cameras -----------------------------------------------------------------

Vec3f origin(const Mat4 &m) { return {m.m[0][3], m.m[1][3], m.m[2][3]}; }
/// The direction of the node's local -z (glTF's cameras and lights look down it).
Vec3f forward(const Mat4 &m) { return normalize(Vec3f(-m.m[0][2], -m.m[1][2], -m.m[2][2])); }
Vec3f upward(const Mat4 &m) { return normalize(Vec3f(m.m[0][1], m.m[1][1], m.m[2][1])); }
json vec(const Vec3f &v) { return json::array({v.x, v.y, v.z}); }

/// The darts light of a KHR_lights_punctual light placed by `toWorld` (1 candela is read
/// as 1 W/sr, 1 lux as an irradiance of 1).
json lightJson(const Document &d, const Placed &pl) {
    const tg::Model &m = d.model;
    JsonPath at = path({"nodes", pl.node, "extensions"});
    if (pl.index < 0 || size_t(pl.index) >= m.lights.size()) d.fail(at, "refers to light " + std::to_string(pl.index) + ", which the file does not have");
    const tg::Light &l = m.lights[size_t(pl.index)];
    JsonPath lat = path({"extensions", "KHR_lights_punctual", "lights", size_t(pl.index)});
    if (!l.color.empty() && l.color.size() != 3) d.fail(lat, "expected \"color\" to have 3 numbers");
    Color3 c = l.color.empty() ? Color3(1) : Color3(float(l.color[0]), float(l.color[1]), float(l.color[2]));
    c *= float(l.intensity);
    if (!(std::min(c.r, std::min(c.g, c.b)) >= 0) || !std::isfinite(c.maxComponent())) d.fail(lat, "expected a finite, non-negative colour and intensity");
    if (l.type == "point") return {{"type", "point_light"}, {"position", vec(origin(pl.toWorld))}, {"intensity", {c.r, c.g, c.b}}};
    if (l.type == "directional") return {{"type", "sun_light"}, {"direction", vec(forward(pl.toWorld))}, {"irradiance", {c.r, c.g, c.b}}};
    if (l.type == "spot") {
        double outer = l.spot.outerConeAngle, inner = l.spot.innerConeAngle;
        if (!(outer > 0) || !(outer <= kPi / 2) || !(inner >= 0) || !(inner < outer))
            d.fail(lat, "expected 0 <= innerConeAngle < outerConeAngle <= pi/2");
        return {{"type", "spot_light"},
                {"position", vec(origin(pl.toWorld))},
                {"direction", vec(forward(pl.toWorld))},
                {"intensity", {c.r, c.g, c.b}},
                {"cutoff_angle", outer * 180 / kPi},
                {"cutoff_blur", (outer - inner) / outer}};
    }
    d.fail(lat, "unknown light type \"" + l.type + "\" (expected point, spot or directional)");
}

}  // namespace

// --- The surface ------------------------------------------------------------------------

namespace {
/// The document of a "gltf" surface's file: the scene file itself when a glTF file is
/// rendered by itself (its bytes are in memory already), else read from disk.
std::shared_ptr<Document> surfaceDocument(const Props &p, SceneBuilder &ctx) {
    std::string written = p.getString({"filename"});
    std::string resolved = ctx.source->resolve(written).string();
    std::string bytes;
    const std::string self = std::filesystem::absolute(ctx.source->filename).lexically_normal().string();
    if (resolved == self) {
        bytes = ctx.source->text;
    } else {
        if (!std::filesystem::exists(resolved)) p.fail("file \"" + written + "\" not found (looked for " + resolved + ")", {"filename"});
        try {
            bytes = readFileBytes(resolved, kMaxFileBytes);
        } catch (const std::exception &e) {
            p.fail("cannot read glTF file \"" + written + "\": " + e.what(), {"filename"});
        }
    }
    auto d = readGltf(bytes, resolved == self ? ctx.source->filename : written, resolved);
    for (const std::string &f : d->files) ctx.source->uses(f);
    return d;
}
}  // namespace

void loadGltfSurface(const Props &p, SceneBuilder &ctx, const Transform &xf, MaterialPtr mat, SurfaceOutput &out) {
    std::shared_ptr<Document> doc = surfaceDocument(p, ctx);
    const Document &d = *doc;
    int scene = -1;
    if (p.has({"scene"})) {
        scene = p.getInt({"scene"}, 0);
        if (scene < 0) p.fail("expected a scene index >= 0", {"scene"});
    }
    Placements placed = walkNodes(d, scene, p.has({"scene"}) ? p.pathOf(p.keyOf({"scene"})) : JsonPath{});
    const std::string prefix = p.getString({"material_prefix"}, "");
    const bool explicitMat = p.has({"material"});

    MaterialWriter writer(*doc, ctx);
    std::map<std::pair<int, bool>, MaterialPtr> materials;
    auto materialFor = [&](int index, bool colors) -> MaterialPtr {
        if (index >= int(d.model.materials.size())) d.fail({}, "a primitive refers to material " + std::to_string(index) + ", which the file does not have");
        if (index >= 0) {
            auto named = ctx.namedMaterials.find(prefix + d.model.materials[size_t(index)].name);
            if (!d.model.materials[size_t(index)].name.empty() && named != ctx.namedMaterials.end()) return named->second;
        }
        if (explicitMat && mat) return mat;
        MaterialPtr &m = materials[{index, colors}];
        if (!m) {
            json &j = ctx.madeJson.emplace_back(writer.material(index, colors));
            m = ctx.createMaterial(Props(j, ctx.source, {"gltf", "materials", size_t(std::max(index, 0))}));
        }
        return m;
    };

    // Each mesh's primitives, read once; a mesh that several nodes place is instanced.
    std::map<int, int> uses;
    for (const Placed &pl : placed.meshes) ++uses[pl.index];
    struct Prototype {
        std::shared_ptr<const MeshPrototype> mesh;
        int material;
        bool colors;
    };
    std::map<int, std::vector<Prototype>> prototypes;
    size_t skipped = 0, degenerate = 0;
    for (const Placed &pl : placed.meshes) {
        if (pl.index < 0 || size_t(pl.index) >= d.model.meshes.size())
            d.fail(path({"nodes", pl.node, "mesh"}), "refers to mesh " + std::to_string(pl.index) + ", which the file does not have");
        std::optional<Mat4> inv = pl.toWorld.inverse();
        if (!inv) {
            const_cast<Document &>(d).warn(path({"nodes", pl.node}), "its transform is singular (a scale of 0): its mesh is left out");
            continue;
        }
        const Transform toWorld = xf * Transform(pl.toWorld, *inv);
        const tg::Mesh &mesh = d.model.meshes[size_t(pl.index)];
        const bool instance = ctx.instancing && uses[pl.index] > 1;
        if (instance && !prototypes.count(pl.index)) {
            std::vector<Prototype> &list = prototypes[pl.index];
            for (size_t k = 0; k < mesh.primitives.size(); ++k) {
                bool skip;
                MeshData md = readPrimitive(d, size_t(pl.index), k, skip);
                if (skip) continue;
                const bool colors = !md.colors.empty();
                auto local = std::make_shared<TriangleMesh>(std::move(md), Transform());
                if (local->primitiveCount() == 0) continue;
                list.push_back({std::make_shared<MeshPrototype>(std::move(local)), mesh.primitives[k].material, colors});
            }
        }
        if (instance) {
            for (const Prototype &pr : prototypes[pl.index]) {
                auto s = std::make_shared<InstancedMesh>(pr.mesh, toWorld);
                s->setMaterial(materialFor(pr.material, pr.colors));
                out.shapes.push_back(s);
            }
            continue;
        }
        for (size_t k = 0; k < mesh.primitives.size(); ++k) {
            bool skip;
            MeshData md = readPrimitive(d, size_t(pl.index), k, skip);
            if (skip) {
                ++skipped;
                continue;
            }
            const bool colors = !md.colors.empty();
            auto s = std::make_shared<TriangleMesh>(std::move(md), toWorld);
            if (s->primitiveCount() == 0) {
                ++degenerate;
                continue;
            }
            s->setMaterial(materialFor(mesh.primitives[k].material, colors));
            out.shapes.push_back(s);
        }
    }
    std::vector<std::string> &w = doc->warnings;
    if (skipped) w.push_back(std::to_string(skipped) + " primitives of points or lines are left out (they have no area)");
    if (degenerate) w.push_back(std::to_string(degenerate) + " primitives have only degenerate triangles and are left out");
    for (const Placed &pl : placed.lights) {
        json &j = ctx.madeJson.emplace_back(lightJson(d, pl));
        Props lp(j, ctx.source, {"gltf", "lights", pl.node});
        out.lights.push_back(lightRegistry().factory(lp)(lp, ctx, xf));
    }
    for (const std::string &m : doc->warnings) p.warn("glTF " + d.name + ": " + m, {"filename"});
    p.ignore({"scene"});
}

nlohmann::json gltfSceneJson(const std::string &bytes, const std::string &filename, SceneSource &src) {
    const std::string resolved = std::filesystem::absolute(filename).lexically_normal().string();
    std::shared_ptr<Document> doc = readGltf(bytes, filename, resolved);
    const Document &d = *doc;
    Placements placed = walkNodes(d, -1, {});
    json scene = json::object();
    json surface = {{"type", "gltf"}, {"filename", std::filesystem::path(resolved).filename().string()}};
    scene["surfaces"] = json::array({surface});
    scene["integrator"] = {{"type", "path_tracer_mis"}};
    scene["sampler"] = {{"type", "sobol"}, {"samples", 64}};
    json camera;
    int width = 960, height = 720;
    if (!placed.cameras.empty()) {
        const Placed &pl = placed.cameras[0];
        if (pl.index < 0 || size_t(pl.index) >= d.model.cameras.size())
            d.fail(path({"nodes", pl.node, "camera"}), "refers to camera " + std::to_string(pl.index) + ", which the file does not have");
        const tg::Camera &c = d.model.cameras[size_t(pl.index)];
        JsonPath cat = path({"cameras", size_t(pl.index)});
        const Vec3f from = origin(pl.toWorld), dir = forward(pl.toWorld), up = upward(pl.toWorld);
        if (!std::isfinite(lengthSquared(dir)) || !std::isfinite(lengthSquared(up))) d.fail(cat, "the camera's node has a singular transform");
        camera["transform"] = {{"from", vec(from)}, {"at", vec(from + dir)}, {"up", vec(up)}};
        if (c.type == "perspective") {
            const double fov = c.perspective.yfov * 180 / kPi;
            if (!(fov > 0) || !(fov < 180)) d.fail(cat, "expected a yfov in (0, pi)");
            camera["type"] = "perspective";
            camera["vfov"] = fov;
            if (c.perspective.aspectRatio > 0) width = int(std::clamp(std::lround(height * c.perspective.aspectRatio), 1L, 16384L));
        } else if (c.type == "orthographic") {
            if (!(c.orthographic.ymag > 0) || !(c.orthographic.xmag > 0)) d.fail(cat, "expected xmag and ymag > 0");
            camera["type"] = "orthographic";
            camera["height"] = 2 * c.orthographic.ymag;
            width = int(std::clamp(std::lround(height * c.orthographic.xmag / c.orthographic.ymag), 1L, 16384L));
        } else {
            d.fail(cat, "unknown camera type \"" + c.type + "\" (expected perspective or orthographic)");
        }
        if (placed.cameras.size() > 1) src.warn(filename + ": the file has " + std::to_string(placed.cameras.size()) + " cameras; the first is used");
    } else {
        // Framing the scene's bounds: from the front (+z), a little above and to the right,
        // with a vertical field of view of 39.6 degrees (Blender's default lens).
        Bounds3 b;
        for (const Placed &pl : placed.meshes)
            if (pl.index >= 0 && size_t(pl.index) < d.model.meshes.size()) b.expand(meshBounds(d, pl.index, pl.toWorld));
        Vec3f centre(0), extent(1);
        if (b.lo.x <= b.hi.x && std::isfinite(lengthSquared(b.hi - b.lo))) {
            centre = (b.lo + b.hi) * 0.5f;
            extent = b.hi - b.lo;
        }
        const float radius = std::max(0.5f * length(extent), 1e-6f), fov = 39.6f;
        const float distance = 1.1f * radius / std::sin(fov * 0.5f * kPi / 180);
        const Vec3f dir = normalize(Vec3f(0.35f, 0.3f, 1));
        camera["type"] = "perspective";
        camera["vfov"] = fov;
        camera["transform"] = {{"from", vec(centre + dir * distance)}, {"at", vec(centre)}, {"up", {0, 1, 0}}};
    }
    camera["resolution"] = {width, height};
    scene["camera"] = camera;
    bool lit = !placed.lights.empty();
    for (size_t i = 0; i < d.model.materials.size() && !lit; ++i) {
        const std::vector<double> &f = d.model.materials[i].emissiveFactor;
        lit = f.size() == 3 && (f[0] > 0 || f[1] > 0 || f[2] > 0);
    }
    if (!lit) {
        scene["background"] = 1;
        src.warn(filename + ": the file has no lights: it is lit by a uniform white environment (background 1)");
    }
    return scene;
}

}  // namespace musa
