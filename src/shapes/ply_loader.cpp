#include "shapes/ply_loader.h"
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include "core/resources.h"

namespace musa {

namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parseType(std::string_view name, Type &t) {
    static const std::pair<const char *, Type> names[] = {
        {"char", Type::Int8},     {"int8", Type::Int8},     {"uchar", Type::UInt8},     {"uint8", Type::UInt8},
        {"short", Type::Int16},   {"int16", Type::Int16},   {"ushort", Type::UInt16},   {"uint16", Type::UInt16},
        {"int", Type::Int32},     {"int32", Type::Int32},   {"uint", Type::UInt32},     {"uint32", Type::UInt32},
        {"float", Type::Float32}, {"float32", Type::Float32}, {"double", Type::Float64}, {"float64", Type::Float64}};
    for (const auto &[n, type] : names)
        if (name == n) {
            t = type;
            return true;
        }
    return false;
}

size_t typeSize(Type t) {
    switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
    }
    return 1;
}

bool isInteger(Type t) { return t != Type::Float32 && t != Type::Float64; }

/// The largest value of an unsigned integer type (colours are divided by it), else 1.
double colorScale(Type t) {
    switch (t) {
    case Type::UInt8: return 255;
    case Type::UInt16: return 65535;
    case Type::UInt32: return 4294967295.0;
    case Type::Int8: return 127;
    case Type::Int16: return 32767;
    case Type::Int32: return 2147483647.0;
    default: return 1;
    }
}

struct Property {
    std::string name;
    Type type = Type::Float32;
    bool list = false;
    Type countType = Type::UInt8;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> props;
    size_t line = 0;  // of its `element` line in the header

    int find(std::string_view n) const {
        for (size_t i = 0; i < props.size(); ++i)
            if (props[i].name == n && !props[i].list) return int(i);
        return -1;
    }
    /// The fewest bytes one item can take in the body.
    uint64_t minBytes(bool ascii) const {
        uint64_t b = 0;
        for (const Property &p : props) b += ascii ? 2 : typeSize(p.list ? p.countType : p.type);
        return b;
    }
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

std::string_view nextWord(std::string_view &s) {
    size_t b = s.find_first_not_of(" \t");
    if (b == std::string_view::npos) return s = {}, std::string_view();
    size_t e = s.find_first_of(" \t", b);
    std::string_view w = s.substr(b, e == std::string_view::npos ? std::string_view::npos : e - b);
    s.remove_prefix(e == std::string_view::npos ? s.size() : e);
    return w;
}

[[noreturn]] void headerError(size_t line, const std::string &what) {
    throw std::runtime_error("header line " + std::to_string(line) + ": " + what);
}

/// Reads the values of the body, one at a time, in the file's format; errors name the
/// element and item being read, and the byte offset (and, in ASCII, the line).
class BodyReader {
public:
    BodyReader(std::string_view bytes, size_t start, Format f, size_t line)
        : data_(bytes), pos_(start), format_(f), line_(line) {}

    void at(const Element &e, uint64_t item) {
        element_ = &e;
        item_ = item;
    }
    size_t remaining() const { return data_.size() - pos_; }

    double value(Type t) {
        if (format_ == Format::Ascii) return asciiValue(t);
        const size_t n = typeSize(t);
        if (remaining() < n) fail("the file ends inside it");
        unsigned char b[8];
        std::memcpy(b, data_.data() + pos_, n);
        pos_ += n;
        if (format_ == Format::BinaryBig) std::reverse(b, b + n);
        switch (t) {
        case Type::Int8: { int8_t v; std::memcpy(&v, b, 1); return v; }
        case Type::UInt8: return b[0];
        case Type::Int16: { int16_t v; std::memcpy(&v, b, 2); return v; }
        case Type::UInt16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
        case Type::Int32: { int32_t v; std::memcpy(&v, b, 4); return v; }
        case Type::UInt32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
        case Type::Float32: { float v; std::memcpy(&v, b, 4); return v; }
        case Type::Float64: { double v; std::memcpy(&v, b, 8); return v; }
        }
        return 0;
    }

    /// A list's length: a non-negative integer whose items the rest of the file can hold.
    uint64_t listLength(const Property &p) {
        double n = value(p.countType);
        if (!(n >= 0) || n != std::floor(n)) fail("the list " + p.name + " has a length of " + number(n));
        const uint64_t perItem = format_ == Format::Ascii ? 2 : typeSize(p.type);
        if (n > double(remaining() / perItem))
            fail("the list " + p.name + " has " + number(n) + " entries, more than the rest of the file holds");
        return uint64_t(n);
    }

    [[noreturn]] void fail(const std::string &what) const {
        std::string where = element_ ? "element " + element_->name + ", item " + std::to_string(item_) : "body";
        if (format_ == Format::Ascii) where = "line " + std::to_string(line_) + ", " + where;
        throw std::runtime_error(where + " (byte " + std::to_string(pos_) + "): " + what);
    }

    static std::string number(double v) {
        char buf[32];
        auto r = std::to_chars(buf, buf + sizeof buf, v);
        return std::string(buf, r.ptr);
    }

private:
    double asciiValue(Type t) {
        while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
            if (data_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ == data_.size()) fail("the file ends inside it");
        size_t end = pos_;
        while (end < data_.size() && !std::isspace(static_cast<unsigned char>(data_[end]))) ++end;
        std::string_view word = data_.substr(pos_, end - pos_);
        double v = 0;
        const char *first = word.data(), *last = word.data() + word.size();
        if (!word.empty() && word[0] == '+') ++first;
        auto r = std::from_chars(first, last, v);
        if (r.ec != std::errc() || r.ptr != last)
            fail("expected a number, got \"" + std::string(word.substr(0, 40)) + "\"");
        if (isInteger(t) && v != std::floor(v))
            fail("expected an integer, got \"" + std::string(word.substr(0, 40)) + "\"");
        pos_ = end;
        return v;
    }

    std::string_view data_;
    size_t pos_;
    Format format_;
    size_t line_;
    const Element *element_ = nullptr;
    uint64_t item_ = 0;
};

/// Where the vertex element's properties are (-1: absent).
struct VertexLayout {
    int p[3] = {-1, -1, -1}, n[3] = {-1, -1, -1}, uv[2] = {-1, -1}, c[3] = {-1, -1, -1};

    explicit VertexLayout(const Element &e) {
        for (int k = 0; k < 3; ++k) p[k] = e.find(std::string(1, "xyz"[k]));
        for (int k = 0; k < 3; ++k) n[k] = e.find(std::string("n") + "xyz"[k]);
        const char *uvNames[][2] = {{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
        for (auto &names : uvNames)
            if (uv[0] < 0 && e.find(names[0]) >= 0 && e.find(names[1]) >= 0) uv[0] = e.find(names[0]), uv[1] = e.find(names[1]);
        const char *colorNames[][3] = {{"red", "green", "blue"}, {"r", "g", "b"}};
        for (auto &names : colorNames)
            if (c[0] < 0 && e.find(names[0]) >= 0 && e.find(names[1]) >= 0 && e.find(names[2]) >= 0)
                for (int k = 0; k < 3; ++k) c[k] = e.find(names[k]);
    }
    bool hasNormals() const { return n[0] >= 0 && n[1] >= 0 && n[2] >= 0; }
};

}  // namespace

PlyData parsePly(std::string_view bytes) {
    // The header: lines up to end_header.
    size_t pos = 0, line = 0;
    auto nextLine = [&](std::string_view &out) {
        if (pos >= bytes.size()) return false;
        size_t e = bytes.find('\n', pos);
        size_t end = e == std::string_view::npos ? bytes.size() : e;
        out = bytes.substr(pos, end - pos);
        if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
        pos = e == std::string_view::npos ? bytes.size() : e + 1;
        ++line;
        return true;
    };
    std::string_view text;
    if (!nextLine(text) || text != "ply") throw std::runtime_error("not a PLY file (its first line is not \"ply\")");
    Format format = Format::Ascii;
    bool haveFormat = false, ended = false;
    std::vector<Element> elements;
    while (!ended && nextLine(text)) {
        std::string_view rest = text;
        std::string_view key = nextWord(rest);
        if (key.empty() || key == "comment" || key == "obj_info") continue;
        if (key == "format") {
            std::string_view f = nextWord(rest), version = nextWord(rest);
            if (f == "ascii") format = Format::Ascii;
            else if (f == "binary_little_endian") format = Format::BinaryLittle;
            else if (f == "binary_big_endian") format = Format::BinaryBig;
            else headerError(line, "unknown format \"" + std::string(f.substr(0, 40)) +
                                       "\" (expected ascii, binary_little_endian or binary_big_endian)");
            if (version != "1.0") headerError(line, "format version \"" + std::string(version.substr(0, 20)) + "\" (expected 1.0)");
            haveFormat = true;
        } else if (key == "element") {
            Element e;
            e.name = std::string(nextWord(rest));
            std::string_view count = nextWord(rest);
            auto r = std::from_chars(count.data(), count.data() + count.size(), e.count);
            if (e.name.empty() || count.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size())
                headerError(line, "expected \"element NAME COUNT\" with a count of 0 or more, got \"" +
                                      std::string(text.substr(0, 60)) + "\"");
            e.line = line;
            elements.push_back(std::move(e));
        } else if (key == "property") {
            if (elements.empty()) headerError(line, "a property before any element");
            Property p;
            std::string_view type = nextWord(rest);
            if (type == "list") {
                p.list = true;
                std::string_view countType = nextWord(rest);
                if (!parseType(countType, p.countType) || !isInteger(p.countType))
                    headerError(line, "a list's length type must be an integer type, got \"" +
                                          std::string(countType.substr(0, 20)) + "\"");
                type = nextWord(rest);
            }
            if (!parseType(type, p.type))
                headerError(line, "unknown property type \"" + std::string(type.substr(0, 20)) +
                                      "\" (expected char, uchar, short, ushort, int, uint, float or double)");
            p.name = std::string(nextWord(rest));
            if (p.name.empty()) headerError(line, "a property without a name");
            elements.back().props.push_back(std::move(p));
        } else if (key == "end_header") {
            ended = true;
        } else {
            headerError(line, "unknown keyword \"" + std::string(key.substr(0, 40)) +
                                  "\" (expected format, element, property, comment or end_header)");
        }
    }
    if (!ended) throw std::runtime_error("the header has no end_header line");
    if (!haveFormat) throw std::runtime_error("the header has no format line");

    const Element *vertex = nullptr, *face = nullptr;
    for (const Element &e : elements) {
        if (e.name == "vertex" && !vertex) vertex = &e;
        if (e.name == "face" && !face) face = &e;
    }
    if (!vertex) throw std::runtime_error("the file has no vertex element");
    if (!face) throw std::runtime_error("the file has no face element (point clouds are not meshes)");
    const VertexLayout layout(*vertex);
    if (layout.p[0] < 0 || layout.p[1] < 0 || layout.p[2] < 0)
        headerError(vertex->line, "the vertex element has no x, y and z properties");
    if (vertex->count > std::numeric_limits<uint32_t>::max())
        headerError(vertex->line, std::to_string(vertex->count) + " vertices, more than 2^32 - 1");
    int indexProp = -1;
    for (size_t i = 0; i < face->props.size(); ++i)
        if (face->props[i].list && (face->props[i].name == "vertex_indices" || face->props[i].name == "vertex_index"))
            indexProp = int(i);
    if (indexProp < 0) headerError(face->line, "the face element has no vertex_indices list");
    if (!isInteger(face->props[size_t(indexProp)].type))
        headerError(face->line, "vertex_indices must be a list of integers");

    // Every element's items must fit in what follows the header (each item takes at least
    // its minimum size), before anything is allocated for them.
    const bool ascii = format == Format::Ascii;
    const uint64_t body = bytes.size() - pos;
    uint64_t least = 0;
    for (const Element &e : elements) {
        uint64_t per = e.minBytes(ascii);
        if (e.count > 0 && per == 0) headerError(e.line, "element " + e.name + " has items but no properties");
        if (per > 0 && e.count > (body - std::min(body, least)) / per + (ascii ? 1 : 0))
            headerError(e.line, "element " + e.name + " has " + std::to_string(e.count) +
                                    " items, more than the file's " + std::to_string(body) + " bytes after the header hold");
        least += e.count * per;
    }

    PlyData out;
    MeshData &m = out.mesh;
    const size_t nv = size_t(vertex->count);
    checkMemory(uint64_t(nv) * (sizeof(Vec3f) * 2 + sizeof(Vec2f) + sizeof(Color3)), "a PLY mesh of " + std::to_string(nv) + " vertices");
    m.positions.resize(nv);
    if (layout.hasNormals()) m.normals.resize(nv);
    if (layout.uv[0] >= 0) m.uvs.resize(nv);
    if (layout.c[0] >= 0) m.colors.resize(nv);
    const double colorScales[3] = {
        layout.c[0] >= 0 ? colorScale(vertex->props[size_t(layout.c[0])].type) : 1,
        layout.c[1] >= 0 ? colorScale(vertex->props[size_t(layout.c[1])].type) : 1,
        layout.c[2] >= 0 ? colorScale(vertex->props[size_t(layout.c[2])].type) : 1};

    BodyReader in(bytes, pos, format, line + 1);
    std::vector<double> values;
    std::vector<uint32_t> polygon;
    size_t shortFaces = 0, degenerate = 0;
    bool vertexRead = false;
    std::vector<std::pair<uint64_t, uint32_t>> pendingChecks;  // faces read before the vertices
    for (const Element &e : elements) {
        const bool isVertex = &e == vertex, isFace = &e == face;
        values.assign(e.props.size(), 0);
        for (uint64_t item = 0; item < e.count; ++item) {
            in.at(e, item);
            for (size_t k = 0; k < e.props.size(); ++k) {
                const Property &p = e.props[k];
                if (!p.list) {
                    values[k] = in.value(p.type);
                    continue;
                }
                uint64_t n = in.listLength(p);
                if (!(isFace && int(k) == indexProp)) {
                    for (uint64_t j = 0; j < n; ++j) in.value(p.type);
                    continue;
                }
                polygon.clear();
                for (uint64_t j = 0; j < n; ++j) {
                    double idx = in.value(p.type);
                    if (!(idx >= 0) || idx >= double(std::numeric_limits<uint32_t>::max()))
                        in.fail("vertex index " + BodyReader::number(idx) + " is out of range");
                    if (vertexRead && idx >= double(nv))
                        in.fail("vertex index " + BodyReader::number(idx) + " is out of range (the file has " +
                                std::to_string(nv) + " vertices)");
                    polygon.push_back(uint32_t(idx));
                }
                if (polygon.size() < 3) {
                    ++shortFaces;
                    continue;
                }
                ++out.polygons;
                for (size_t j = 1; j + 1 < polygon.size(); ++j) {
                    if (polygon[0] == polygon[j] || polygon[j] == polygon[j + 1] || polygon[0] == polygon[j + 1]) {
                        ++degenerate;
                        continue;
                    }
                    m.indices.insert(m.indices.end(), {polygon[0], polygon[j], polygon[j + 1]});
                }
                if (!vertexRead)
                    for (uint32_t v : polygon) pendingChecks.emplace_back(item, v);
            }
            if (!isVertex) continue;
            const size_t i = size_t(item);
            const Vec3f pos3{float(values[size_t(layout.p[0])]), float(values[size_t(layout.p[1])]),
                             float(values[size_t(layout.p[2])])};
            if (!std::isfinite(pos3.x) || !std::isfinite(pos3.y) || !std::isfinite(pos3.z))
                in.fail("the position is not finite");
            m.positions[i] = pos3;
            if (!m.normals.empty())
                m.normals[i] = Vec3f(float(values[size_t(layout.n[0])]), float(values[size_t(layout.n[1])]),
                                     float(values[size_t(layout.n[2])]));
            if (!m.uvs.empty()) m.uvs[i] = Vec2f(float(values[size_t(layout.uv[0])]), float(values[size_t(layout.uv[1])]));
            if (!m.colors.empty())
                for (int c = 0; c < 3; ++c) m.colors[i][c] = float(values[size_t(layout.c[c])] / colorScales[c]);
        }
        if (isVertex) vertexRead = true;
    }
    for (const auto &[item, v] : pendingChecks)
        if (v >= nv)
            throw std::runtime_error("element face, item " + std::to_string(item) + ": vertex index " + std::to_string(v) +
                                     " is out of range (the file has " + std::to_string(nv) + " vertices)");
    if (!m.normals.empty()) {
        bool usable = true;
        for (const Vec3f &n : m.normals) usable = usable && std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z);
        if (!usable) {
            out.warnings.push_back("some vertex normals are not finite: the mesh is shaded flat");
            m.normals.clear();
        }
    }
    if (shortFaces) out.warnings.push_back(std::to_string(shortFaces) + " faces with fewer than 3 vertices were skipped");
    if (degenerate) out.warnings.push_back(std::to_string(degenerate) + " triangles that repeat a vertex were skipped");
    if (in.remaining() > 0 && !ascii)
        out.warnings.push_back(std::to_string(in.remaining()) + " bytes after the last element were ignored");
    return out;
}

PlyData loadPly(const std::string &path) {
    return parsePly(readFileBytes(path));
}

}  // namespace musa
