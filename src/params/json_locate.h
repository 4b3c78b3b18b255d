// Finds where a value lives in JSON source text, so that errors found after parsing
// can still name a line and column. Only run when an error is reported.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace musa {

/// One step of a JSON path: an object key, or an array index.
struct JsonPathElem {
    std::string key;
    size_t index = 0;
    bool isIndex = false;
    JsonPathElem(std::string k) : key(std::move(k)) {}
    JsonPathElem(const char *k) : key(k) {}
    JsonPathElem(size_t i) : index(i), isIndex(true) {}
};
using JsonPath = std::vector<JsonPathElem>;

/// "surfaces[3].radius"
std::string formatJsonPath(const JsonPath &path);

/// Byte offset of the value at `path` (or of its key, when `atKey`) in JSON text that
/// may contain // and /* */ comments; nothing if the path cannot be followed.
std::optional<size_t> locateJsonPath(std::string_view text, const JsonPath &path, bool atKey = false);

/// Byte offset of the first `[` or `{` nested deeper than `limit` levels in JSON text that
/// may contain comments (found without recursion); nothing if none is.
std::optional<size_t> findNestingDeeperThan(std::string_view text, size_t limit);

/// 1-based line and column of a byte offset.
std::pair<int, int> lineColumn(std::string_view text, size_t offset);

}  // namespace musa
