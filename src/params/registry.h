// One registry per kind of scene object (texture, material, medium, light, background,
// surface, camera, sampler, pixel filter, integrator), each beside its types
// (textures/registry.h, ...), keyed by the canonical "type" name. A factory reads its
// object through Props and resolves references through the LoadContext; some kinds
// pass more (a light its placement). Unknown names get the nearest one, or the list.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>
#include "params/names.h"
#include "params/props.h"

namespace musa {

class LoadContext;

template <class T, class... Args>
class Registry {
public:
    using Factory = std::function<std::shared_ptr<T>(const Props &, LoadContext &, Args...)>;

    /// `kind` names the registry in errors ("unknown material type"); `defaultType` is the
    /// type of an object without "type" (nullptr: "type" is required); `note` is added to
    /// the error for an unknown type (what else the value could have been).
    explicit Registry(std::string kind, const char *defaultType = nullptr, std::string note = "")
        : kind_(std::move(kind)), default_(defaultType ? defaultType : ""), note_(std::move(note)) {}

    /// Registers a factory under its name and any aliases (darts and Mitsuba spellings).
    Registry &add(std::initializer_list<const char *> names, Factory f) {
        for (const char *n : names) factories_[canonicalName(n)] = f;
        primary_.push_back(*names.begin());
        return *this;
    }

    bool contains(const std::string &type) const { return factories_.count(canonicalName(type)) > 0; }

    /// The object `p` describes; a located SceneError for an unknown type, and for keys
    /// its factory did not read.
    std::shared_ptr<T> create(const Props &p, LoadContext &ctx, Args... args) const {
        std::shared_ptr<T> obj = factory(p)(p, ctx, args...);
        p.checkUnused();
        return obj;
    }

    /// The factory for `p`'s type (for callers that check unused keys themselves).
    const Factory &factory(const Props &p) const {
        std::string type = p.type(default_.empty() ? nullptr : default_.c_str());
        auto it = factories_.find(type);
        if (it == factories_.end())
            failUnknown(p, p.pathOf("type"), p.has({"type"}) ? p.raw()["type"].template get<std::string>() : type);
        return it->second;
    }

    /// The error for an unknown type name `raw`, placed at `at` in `p`'s file.
    [[noreturn]] void failUnknown(const Props &p, const JsonPath &at, const std::string &raw) const {
        std::string hint = didYouMean(canonicalName(raw), allNames());
        if (hint.empty()) hint = " (expected one of: " + join(primary_) + ")";
        p.failAt(at, "unknown " + kind_ + " type \"" + raw + "\"" + hint + (note_.empty() ? "" : "; " + note_));
    }

    const std::string &kind() const { return kind_; }
    const std::vector<std::string> &names() const { return primary_; }
    /// Every name the registry accepts, aliases included, in canonical form.
    std::vector<std::string> allNames() const {
        std::vector<std::string> all;
        for (auto &[k, v] : factories_) all.push_back(k);
        return all;
    }

private:
    static std::string join(const std::vector<std::string> &v) {
        std::string s;
        for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
        return s;
    }
    std::string kind_, default_, note_;
    std::map<std::string, Factory> factories_;
    std::vector<std::string> primary_;
};

}  // namespace musa
