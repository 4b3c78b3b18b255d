#include "shapes/obj_loader.h"
#include "core/resources.h"
#include "core/rng.h"
#include <tiny_obj_loader.h>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <map>
#include <set>
#include <sstream>
#include <streambuf>
#include <string_view>
#include <unordered_map>

namespace musa {

namespace {

/// Calls f(line, lineNumber) for every line of a stream.
template <typename F>
void forEachLine(std::istream &in, F &&f) {
    size_t lineNo = 0;
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        f(std::string_view(line), ++lineNo);
    }
}

std::string_view nextToken(std::string_view &s) {
    size_t b = s.find_first_not_of(" \t");
    if (b == std::string_view::npos) {
        s = {};
        return {};
    }
    size_t e = s.find_first_of(" \t", b);
    std::string_view tok = s.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b);
    s.remove_prefix(e == std::string_view::npos ? s.size() : e);
    return tok;
}

std::string trimmed(std::string_view s) {
    size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
    return b == std::string_view::npos ? std::string() : std::string(s.substr(b, e - b + 1));
}

/// One pass over the OBJ text before parsing: refuses malformed numbers (tinyobjloader
/// reads them as 0) and gathers the material library: the mtllib files, plus an empty
/// entry for every `usemtl` name they do not define, so that names survive (darts maps
/// them to scene materials even when no .mtl exists). Counts vertices and faces, so that
/// the arrays are allocated once.
struct ObjCounts {
    size_t vertices = 0, faces = 0;
};

std::string scanObj(std::istream &objText, const std::filesystem::path &dir, std::vector<std::string> &warnings,
                    std::vector<std::string> &libraries, ObjCounts &counts) {
    std::string mtl;
    std::set<std::string> used;
    std::string number;
    forEachLine(objText, [&](std::string_view line, size_t lineNo) {
        std::string_view rest = line;
        std::string_view key = nextToken(rest);
        if (key == "f") {
            int corners = 0;
            while (corners < 3 && !nextToken(rest).empty()) ++corners;
            counts.faces += corners == 3;
        } else if (key == "v" || key == "vn" || key == "vt") {
            counts.vertices += key == "v";
            for (std::string_view tok = nextToken(rest); !tok.empty(); tok = nextToken(rest)) {
                number.assign(tok);
                char *end = nullptr;
                double d = std::strtod(number.c_str(), &end);
                if (end != number.c_str() + number.size() || !std::isfinite(d))
                    throw std::runtime_error("line " + std::to_string(lineNo) + ": \"" + number +
                                             "\" is not a finite number (" + std::string(key) + ")");
            }
        } else if (key == "mtllib") {
            std::string name = trimmed(rest);
            if (name.empty()) return;
            std::filesystem::path f = dir / name;
            std::error_code ec;
            if (!std::filesystem::exists(f, ec)) {
                warnings.push_back("material library " + name + " not found");
                return;
            }
            try {
                mtl += readFileBytes(f.string(), uint64_t(1) << 28) + "\n";
                libraries.push_back(f.lexically_normal().string());
            } catch (const std::exception &e) {
                throw std::runtime_error("material library " + name + ": " + e.what());
            }
        } else if (key == "usemtl") {
            std::string name = trimmed(rest);
            if (!name.empty()) used.insert(name);
        }
    });
    std::set<std::string> defined;
    std::istringstream mtlLines(mtl);
    forEachLine(mtlLines, [&](std::string_view line, size_t) {
        std::string_view rest = line;
        if (nextToken(rest) == "newmtl") defined.insert(std::string(nextToken(rest)));
    });
    for (const auto &u : used)
        if (!defined.count(u)) mtl += "\nnewmtl " + u + "\nKd 0.8 0.8 0.8\n";
    return mtl;
}

/// An input stream reading a string in place (std::istringstream would copy it).
class ViewStream : public std::istream {
public:
    explicit ViewStream(std::string &s) : std::istream(nullptr), buf_(s) { rdbuf(&buf_); }

private:
    struct Buf : std::streambuf {
        explicit Buf(std::string &s) { setg(s.data(), s.data(), s.data() + s.size()); }
    } buf_;
};

using OpenStream = std::function<std::unique_ptr<std::istream>()>;

ObjData parseObjStream(const OpenStream &open, const std::filesystem::path &dir);

/// Builds the mesh while tinyobjloader streams the file through callbacks, so no
/// per-face or per-corner tables of its own are kept: corners sharing (vertex, normal,
/// uv) become one vertex as they arrive; corners with a position only go through a flat
/// table of 4 bytes per OBJ vertex.
struct Builder {
    std::vector<Vec3f> v, vn;
    std::vector<Vec2f> vt;
    std::vector<uint32_t> flat;  // OBJ vertex -> mesh vertex, for corners with no normal or uv
    struct Key {
        int v, n, t;
        bool operator==(const Key &o) const { return v == o.v && n == o.n && t == o.t; }
    };
    struct KeyHash {
        size_t operator()(const Key &k) const {
            return size_t(hashCombine((uint64_t(uint32_t(k.v)) << 32) | uint32_t(k.n), uint32_t(k.t)));
        }
    };
    std::unordered_map<Key, uint32_t, KeyHash> remap;
    MeshData mesh;  // normals and uvs are zero where a corner has none (then dropped)
    std::vector<uint32_t> faceMaterial;  // empty until the first usemtl
    const std::map<std::string, uint32_t> *materialIndex = nullptr;
    uint32_t material = kNoObjMaterial;
    bool allN = true, allT = true;
    static constexpr int kMaxEarClip = 64;
    bool hugePolygons = false;  // some polygon had more corners than that, and became a fan
    std::string error;
    std::vector<Key> face;
    std::vector<uint32_t> polygon;

    // OBJ indices count from 1; negative ones count back from the last element read.
    // Only elements already read may be named.
    static int resolve(int raw, size_t count) {
        long r = raw > 0 ? long(raw) - 1 : raw < 0 ? long(count) + raw : -1;
        return r >= 0 && size_t(r) < count ? int(r) : -1;
    }

    uint32_t newVertex(const Key &k) {
        mesh.positions.push_back(v[size_t(k.v)]);
        if (!vn.empty()) mesh.normals.push_back(k.n >= 0 ? vn[size_t(k.n)] : Vec3f(0));
        if (!vt.empty()) mesh.uvs.push_back(k.t >= 0 ? vt[size_t(k.t)] : Vec2f(0, 0));
        return uint32_t(mesh.positions.size() - 1);
    }

    uint32_t vertexFor(const Key &k) {
        if (k.n < 0 && k.t < 0) {
            uint32_t &slot = flat[size_t(k.v)];
            if (slot == ~0u) slot = newVertex(k);
            return slot;
        }
        auto it = remap.find(k);
        if (it != remap.end()) return it->second;
        uint32_t i = newVertex(k);
        remap.emplace(k, i);
        return i;
    }

    void setMaterial(uint32_t m) {
        if (faceMaterial.empty() && m != kNoObjMaterial) faceMaterial.assign(mesh.indices.size() / 3, kNoObjMaterial);
        material = m;
    }

    void triangle(uint32_t a, uint32_t b, uint32_t c) {
        mesh.indices.insert(mesh.indices.end(), {a, b, c});
        if (!faceMaterial.empty() || material != kNoObjMaterial) faceMaterial.push_back(material);
    }

    void addFace(const tinyobj::index_t *idx, int n) {
        if (!error.empty() || n < 3) return;  // points and lines are not surfaces
        // A normal or uv read after the first vertices were made: give those a zero one
        // (all are dropped at the end unless every corner has one).
        if (!vn.empty()) mesh.normals.resize(mesh.positions.size());
        if (!vt.empty()) mesh.uvs.resize(mesh.positions.size());
        face.clear();
        for (int k = 0; k < n; ++k) {
            Key key{resolve(idx[k].vertex_index, v.size()), -1, -1};
            if (key.v < 0) {
                error = "face refers to a vertex that does not exist";
                return;
            }
            if (idx[k].normal_index != 0) {
                key.n = resolve(idx[k].normal_index, vn.size());
                if (key.n < 0) {
                    error = "face refers to a normal that does not exist";
                    return;
                }
            }
            if (idx[k].texcoord_index != 0) {
                key.t = resolve(idx[k].texcoord_index, vt.size());
                if (key.t < 0) {
                    error = "face refers to a texture coordinate that does not exist";
                    return;
                }
            }
            allN = allN && key.n >= 0;
            allT = allT && key.t >= 0;
            face.push_back(key);
        }
        polygon.clear();
        for (const Key &k : face) polygon.push_back(vertexFor(k));
        if (n == 3) {
            triangle(polygon[0], polygon[1], polygon[2]);
        } else if (n == 4) {
            // Split a quad along its shorter diagonal.
            float d02 = lengthSquared(v[size_t(face[2].v)] - v[size_t(face[0].v)]);
            float d13 = lengthSquared(v[size_t(face[3].v)] - v[size_t(face[1].v)]);
            if (d02 < d13) {
                triangle(polygon[0], polygon[1], polygon[2]);
                triangle(polygon[0], polygon[2], polygon[3]);
            } else {
                triangle(polygon[0], polygon[1], polygon[3]);
                triangle(polygon[1], polygon[2], polygon[3]);
            }
        } else if (n <= kMaxEarClip) {
            earClip();
        } else {  // ear clipping is quadratic to cubic in the corner count
            hugePolygons = true;
            for (int k = 1; k + 1 < n; ++k) triangle(polygon[0], polygon[size_t(k)], polygon[size_t(k + 1)]);
        }
    }

    /// Triangulates a larger polygon by ear clipping in the plane of its Newell normal,
    /// so that concave outlines (an L, a star) are cut correctly; a fan where no ear is
    /// found (a self-intersecting or degenerate outline).
    void earClip() {
        const size_t n = face.size();
        Vec3f normal(0);
        for (size_t k = 0; k < n; ++k) {
            Vec3f a = v[size_t(face[k].v)], b = v[size_t(face[(k + 1) % n].v)];
            normal += Vec3f((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
        }
        Vec3f ax = std::abs(normal.x) > 0.9f * length(normal) ? Vec3f(0, 1, 0) : Vec3f(1, 0, 0);
        Vec3f t = normalize(cross(normal, ax)), s = cross(t, normal);
        std::vector<Vec2f> q(n);
        for (size_t k = 0; k < n; ++k) q[k] = Vec2f(dot(v[size_t(face[k].v)], s), dot(v[size_t(face[k].v)], t));
        auto cross2 = [](Vec2f o, Vec2f a, Vec2f b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
        double area = 0;
        for (size_t k = 0; k < n; ++k) area += double(q[k].x) * q[(k + 1) % n].y - double(q[(k + 1) % n].x) * q[k].y;
        const float orient = area >= 0 ? 1.0f : -1.0f;
        std::vector<size_t> left(n);
        for (size_t k = 0; k < n; ++k) left[k] = k;
        while (left.size() > 3) {
            const size_t m = left.size();
            bool clipped = false;
            for (size_t k = 0; k < m && !clipped; ++k) {
                size_t a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
                if (orient * cross2(q[a], q[b], q[c]) <= 0) continue;  // reflex or flat corner
                bool inside = false;
                for (size_t o : left) {
                    if (o == a || o == b || o == c) continue;
                    if (orient * cross2(q[a], q[b], q[o]) >= 0 && orient * cross2(q[b], q[c], q[o]) >= 0 &&
                        orient * cross2(q[c], q[a], q[o]) >= 0) {
                        inside = true;
                        break;
                    }
                }
                if (inside) continue;
                triangle(polygon[a], polygon[b], polygon[c]);
                left.erase(left.begin() + long(k));
                clipped = true;
            }
            if (!clipped) break;
        }
        for (size_t k = 1; k + 1 < left.size(); ++k) triangle(polygon[left[0]], polygon[left[k]], polygon[left[k + 1]]);
    }
};

}  // namespace

ObjData loadObj(const std::string &path) {
    // The file is streamed twice (a check and gathering pass, then the parse), never held
    // whole: parsed, it takes a little less than its text size.
    checkRegularFile(path);
    std::error_code ec;
    uint64_t size = std::filesystem::file_size(path, ec);
    if (ec) throw FileError(FileError::Other, "cannot read file size");
    checkMemory(size, "an OBJ file of " + formatBytes(size));
    return parseObjStream(
        [&path]() -> std::unique_ptr<std::istream> {
            auto f = std::make_unique<std::ifstream>(path, std::ios::binary);
            if (!*f) throw FileError(FileError::Other, "cannot open file");
            return f;
        },
        std::filesystem::path(path).parent_path());
}

ObjData parseObj(std::string objText, const std::filesystem::path &dir) {
    return parseObjStream([&objText] { return std::make_unique<ViewStream>(objText); }, dir);
}

namespace {

ObjData parseObjStream(const OpenStream &open, const std::filesystem::path &dir) {
    ObjData out;
    ObjCounts counts;
    std::string mtlText = scanObj(*open(), dir, out.warnings, out.libraries, counts);
    {
        std::map<std::string, int> ids;
        std::vector<tinyobj::material_t> materials;
        std::istringstream ms(mtlText);
        std::string warn, err;
        tinyobj::LoadMtl(&ids, &materials, &ms, &warn, &err);
        std::istringstream ws(warn);
        for (std::string line; std::getline(ws, line);)
            if (!line.empty()) out.warnings.push_back(line);
        for (const auto &m : materials) {
            ObjMaterial om;
            om.name = m.name;
            om.kd = Color3(float(m.diffuse[0]), float(m.diffuse[1]), float(m.diffuse[2]));
            if (!m.diffuse_texname.empty()) om.mapKd = (dir / m.diffuse_texname).lexically_normal().string();
            out.materials.push_back(om);
        }
    }
    std::map<std::string, uint32_t> materialIndex;
    for (size_t i = 0; i < out.materials.size(); ++i) materialIndex.emplace(out.materials[i].name, uint32_t(i));

    Builder b;
    b.materialIndex = &materialIndex;
    // Sized for positions and triangles (a polygon's extra triangles grow them).
    b.v.reserve(counts.vertices);
    b.flat.reserve(counts.vertices);
    b.mesh.positions.reserve(counts.vertices + 1);  // + the spare element Embree may read
    b.mesh.indices.reserve(3 * counts.faces);
    tinyobj::callback_t cb;
    cb.vertex_cb = [](void *u, tinyobj::real_t x, tinyobj::real_t y, tinyobj::real_t z, tinyobj::real_t) {
        auto &b = *static_cast<Builder *>(u);
        b.v.emplace_back(x, y, z);
        b.flat.push_back(~0u);
    };
    cb.normal_cb = [](void *u, tinyobj::real_t x, tinyobj::real_t y, tinyobj::real_t z) {
        static_cast<Builder *>(u)->vn.emplace_back(x, y, z);
    };
    cb.texcoord_cb = [](void *u, tinyobj::real_t x, tinyobj::real_t y, tinyobj::real_t) {
        static_cast<Builder *>(u)->vt.emplace_back(x, y);
    };
    cb.index_cb = [](void *u, tinyobj::index_t *idx, int n) { static_cast<Builder *>(u)->addFace(idx, n); };
    cb.usemtl_cb = [](void *u, const char *name, int) {
        auto &b = *static_cast<Builder *>(u);
        auto it = b.materialIndex->find(trimmed(name));
        b.setMaterial(it != b.materialIndex->end() ? it->second : kNoObjMaterial);
    };
    {
        std::string warn, err;
        // No material reader: the library was read above; mtllib lines are skipped.
        if (!tinyobj::LoadObjWithCallback(*open(), cb, &b, nullptr, &warn, &err))
            throw std::runtime_error(err.empty() ? "cannot parse OBJ file" : err);
    }
    if (!b.error.empty()) throw std::runtime_error(b.error);
    if (b.hugePolygons)
        out.warnings.push_back("polygons with more than " + std::to_string(Builder::kMaxEarClip) +
                               " corners were split as fans, which is only right if they are convex");
    if (b.mesh.indices.empty()) throw std::runtime_error("OBJ file has no faces");
    // Normals and UVs are used only if every corner has them.
    if (!b.allN) std::vector<Vec3f>().swap(b.mesh.normals);
    if (!b.allT) std::vector<Vec2f>().swap(b.mesh.uvs);
    out.mesh = std::move(b.mesh);
    out.faceMaterial = std::move(b.faceMaterial);
    return out;
}

}  // namespace
}  // namespace musa
