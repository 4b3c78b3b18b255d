// Typed, located access to one JSON object of a scene file.
//
// Every getter takes the key's accepted spellings (separators ' ', '-', '_' are
// equivalent; list other renames as aliases), records that the key was read, and
// reports a wrong type or value as a SceneError naming file:line:col and the JSON
// path. After an object is built, checkUnused() reports keys nobody read, with the
// nearest valid name: an error, as in pbrt-v4 and Mitsuba 3 (a misspelt key would
// otherwise silently render something else), or a warning where the user allows them.
#pragma once
#include <filesystem>
#include <map>
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>
#include "core/transform.h"
#include "core/vector.h"
#include "params/json_locate.h"

namespace musa {

using json = nlohmann::json;

class SceneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The scene file being read: its name, text (for locating errors) and folder.
struct SceneSource {
    std::string filename;  // as given by the user
    std::string text;
    std::filesystem::path dir;
    std::vector<std::string> warnings;
    bool printWarnings = true;
    bool allowUnknownKeys = false;  // unknown keys are warnings, not errors
    /// Every file the scene reads besides itself (resolved), in order: what a render on
    /// another machine needs with it (Scene::files).
    mutable std::vector<std::string> files;
    /// For a scene translated into JSON (a Mitsuba XML file, loader/mitsuba_xml.h): the
    /// "file:line:col" of the element each JSON path (formatJsonPath) came from; where()
    /// names the one of the longest prefix of the path. Empty for JSON scenes.
    std::map<std::string, std::string> origins;

    /// "file:line:col" for a path (just "file" if it cannot be located).
    std::string where(const JsonPath &path, bool atKey = false) const;
    void warn(const std::string &message);
    /// Resolves a path written in the scene against the scene's folder, and records it
    /// among the files.
    std::filesystem::path resolve(const std::string &p) const;
    /// Records a file the scene reads that it does not name itself (an OBJ's material
    /// library or texture).
    void uses(const std::string &resolved) const;
};

using Keys = std::initializer_list<const char *>;

class Props {
public:
    Props(const json &j, std::shared_ptr<SceneSource> src, JsonPath path);

    const json &raw() const { return *j_; }
    const JsonPath &path() const { return path_; }
    SceneSource &source() const { return *src_; }
    const std::shared_ptr<SceneSource> &sourcePtr() const { return src_; }
    bool isObject() const { return j_->is_object(); }

    /// True if any spelling of the key is present (does not mark it read).
    bool has(Keys keys) const;
    /// Raw value of the key, marking it read; nullptr if absent.
    const json *find(Keys keys) const;
    /// Marks each of the keys (and its spellings) as read without using it (accepted but ignored).
    void ignore(Keys keys) const;

    /// The canonical "type" string; error if missing and no default is given.
    std::string type(const char *def = nullptr) const;

    float getFloat(Keys keys, float def) const;
    float getFloat(Keys keys) const;
    /// Requires value > 0 (or >= 0 with allowZero).
    float getPositive(Keys keys, float def, bool allowZero = false) const;
    int getInt(Keys keys, int def) const;
    bool getBool(Keys keys, bool def) const;
    std::string getString(Keys keys, const std::string &def) const;
    std::string getString(Keys keys) const;
    /// A string that must be one of `choices` (compared as canonical names: case, spaces and
    /// underscores do not matter), returned as that choice; `def` if absent. Anything else is
    /// an error listing the choices, with the nearest as a hint.
    std::string getChoice(Keys keys, const std::vector<std::string> &choices, const std::string &def) const;
    Vec2f getVec2(Keys keys, Vec2f def) const;
    Vec3f getVec3(Keys keys, Vec3f def) const;
    Vec3f getVec3(Keys keys) const;
    Color3 getColor(Keys keys, Color3 def) const;
    /// Parses a darts transform (object or array); identity if absent.
    Transform getTransform(Keys keys) const;

    /// Object-valued child (error if not an object).
    Props child(Keys keys) const;
    /// Child props for a value that is already known to exist at `key`.
    Props childAt(const std::string &rawKey) const;
    /// Elements of an array (error if not an array).
    std::vector<Props> array(Keys keys) const;

    /// Converters for values found by find(), reported at `at`.
    float toFloat(const json &v, const JsonPath &at) const;
    Vec3f toVec3(const json &v, const JsonPath &at) const;

    [[noreturn]] void fail(const std::string &message, Keys keys = {}) const;
    [[noreturn]] void failAt(const JsonPath &at, const std::string &message) const;
    void warn(const std::string &message, Keys keys = {}) const;
    /// Fails on the first key that was never read, suggesting the nearest read one (or,
    /// with SceneSource::allowUnknownKeys, warns about each and goes on).
    void checkUnused(const std::vector<std::string> &validKeys = {}) const;

    JsonPath pathOf(const std::string &rawKey) const;
    /// The spelling of the key present in the file, or "" if absent.
    std::string keyOf(Keys keys) const { return rawKey(keys); }

private:
    std::string rawKey(Keys keys) const;  // the spelling present in the file, or ""
    Transform parseTransformObject(const Props &p) const;

    const json *j_;
    std::shared_ptr<SceneSource> src_;
    JsonPath path_;
    std::shared_ptr<std::set<std::string>> used_;     // canonical keys read
    std::shared_ptr<std::set<std::string>> queried_;  // every key asked for: the valid ones
};

/// Short description of a JSON value for messages: 12, "big", an array, an object.
std::string describeJson(const json &v);

}  // namespace musa
