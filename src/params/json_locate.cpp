#include "params/json_locate.h"

namespace musa {

std::string formatJsonPath(const JsonPath &path) {
    std::string s;
    for (const auto &e : path) {
        if (!e.isIndex) {
            if (!s.empty()) s += '.';
            s += e.key;
        } else {
            s += '[' + std::to_string(e.index) + ']';
        }
    }
    return s;
}

std::pair<int, int> lineColumn(std::string_view text, size_t offset) {
    int line = 1, col = 1;
    for (size_t i = 0; i < offset && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++line;
            col = 1;
        } else {
            ++col;
        }
    }
    return {line, col};
}

namespace {

struct Scanner {
    std::string_view t;
    size_t i = 0;
    bool ok = true;

    void ws() {
        while (i < t.size()) {
            char c = t[i];
            if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
                ++i;
            } else if (c == '/' && i + 1 < t.size() && t[i + 1] == '/') {
                while (i < t.size() && t[i] != '\n') ++i;
            } else if (c == '/' && i + 1 < t.size() && t[i + 1] == '*') {
                size_t e = t.find("*/", i + 2);
                i = e == std::string_view::npos ? t.size() : e + 2;
            } else {
                break;
            }
        }
    }
    std::string str() {  // at '"'; returns the raw (escaped) contents
        std::string s;
        ++i;
        while (i < t.size() && t[i] != '"') {
            if (t[i] == '\\' && i + 1 < t.size()) s += t[i++];
            s += t[i++];
        }
        if (i >= t.size()) ok = false;
        ++i;
        return s;
    }
    void value() {
        ws();
        if (i >= t.size()) { ok = false; return; }
        char c = t[i];
        if (c == '"') { str(); return; }
        if (c == '{' || c == '[') {
            char close = c == '{' ? '}' : ']';
            ++i;
            ws();
            if (i < t.size() && t[i] == close) { ++i; return; }
            while (ok && i < t.size()) {
                if (c == '{') {
                    ws();
                    str();
                    ws();
                    if (i >= t.size() || t[i] != ':') { ok = false; return; }
                    ++i;
                }
                value();
                ws();
                if (i < t.size() && t[i] == ',') { ++i; continue; }
                if (i < t.size() && t[i] == close) { ++i; return; }
                ok = false;
            }
            return;
        }
        while (i < t.size() && t[i] != ',' && t[i] != '}' && t[i] != ']' && t[i] != ' ' &&
               t[i] != '\n' && t[i] != '\t' && t[i] != '\r' && t[i] != '/')
            ++i;
    }
};

}  // namespace

std::optional<size_t> findNestingDeeperThan(std::string_view t, size_t limit) {
    size_t depth = 0;
    for (size_t i = 0; i < t.size(); ++i) {
        char c = t[i];
        if (c == '"') {  // skip the string, escapes included
            for (++i; i < t.size() && t[i] != '"'; ++i)
                if (t[i] == '\\') ++i;
        } else if (c == '/' && i + 1 < t.size() && t[i + 1] == '/') {
            while (i < t.size() && t[i] != '\n') ++i;
        } else if (c == '/' && i + 1 < t.size() && t[i + 1] == '*') {
            size_t e = t.find("*/", i + 2);
            if (e == std::string_view::npos) return std::nullopt;
            i = e + 1;
        } else if (c == '[' || c == '{') {
            if (++depth > limit) return i;
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return std::nullopt;
}

std::optional<size_t> locateJsonPath(std::string_view text, const JsonPath &path, bool atKey) {
    Scanner s{text};
    s.ws();
    size_t keyPos = s.i;
    for (const auto &elem : path) {
        s.ws();
        if (s.i >= text.size()) return std::nullopt;
        if (!elem.isIndex) {
            const std::string *key = &elem.key;
            if (text[s.i] != '{') return std::nullopt;
            ++s.i;
            bool found = false;
            while (s.ok) {
                s.ws();
                if (s.i >= text.size() || text[s.i] != '"') return std::nullopt;
                size_t kp = s.i;
                std::string k = s.str();
                s.ws();
                if (s.i >= text.size() || text[s.i] != ':') return std::nullopt;
                ++s.i;
                if (k == *key) {
                    keyPos = kp;
                    found = true;
                    break;
                }
                s.value();
                s.ws();
                if (s.i < text.size() && text[s.i] == ',') { ++s.i; continue; }
                return std::nullopt;
            }
            if (!found) return std::nullopt;
        } else {
            size_t idx = elem.index;
            if (text[s.i] != '[') return std::nullopt;
            ++s.i;
            for (size_t n = 0; n < idx; ++n) {
                s.value();
                s.ws();
                if (!s.ok || s.i >= text.size() || text[s.i] != ',') return std::nullopt;
                ++s.i;
            }
            s.ws();
            keyPos = s.i;
        }
    }
    s.ws();
    if (!s.ok) return std::nullopt;
    return atKey ? keyPos : s.i;
}

}  // namespace musa
