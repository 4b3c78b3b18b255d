// One registry per kind of scene object (texture, material, surface, integrator,
// sampler), keyed by the canonical "type" name. Unknown names get a suggestion.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>
#include "scene/names.h"
#include "scene/props.h"

namespace musa {

class LoadContext;

template <class T>
class Registry {
public:
    using Factory = std::function<std::shared_ptr<T>(const Props &, LoadContext &)>;

    explicit Registry(std::string kind) : kind_(std::move(kind)) {}

    /// Registers a factory under its name and any aliases (darts spellings).
    Registry &add(std::initializer_list<const char *> names, Factory f) {
        for (const char *n : names) factories_[canonicalName(n)] = f;
        primary_.push_back(*names.begin());
        return *this;
    }

    bool contains(const std::string &type) const { return factories_.count(canonicalName(type)) > 0; }

    std::shared_ptr<T> create(const Props &p, LoadContext &ctx, const char *defaultType = nullptr) const {
        std::string type = p.type(defaultType);
        auto it = factories_.find(type);
        if (it == factories_.end()) {
            std::string hint = didYouMean(type, allNames());
            if (hint.empty()) hint = " (expected one of: " + join(primary_) + ")";
            std::string raw = p.has({"type"}) ? p.raw()["type"].template get<std::string>() : type;
            p.failAt(p.pathOf("type"), "unknown " + kind_ + " type \"" + raw + "\"" + hint);
        }
        std::shared_ptr<T> obj = it->second(p, ctx);
        p.checkUnused();
        return obj;
    }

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
    std::string kind_;
    std::map<std::string, Factory> factories_;
    std::vector<std::string> primary_;
};

}  // namespace musa
