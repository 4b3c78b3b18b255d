#include "loader/scene_builder.h"
#include <filesystem>
#include "materials/material.h"
#include "media/medium.h"
#include "params/names.h"
#include "materials/registry.h"
#include "media/registry.h"
#include "textures/registry.h"
#include "textures/constant.h"

namespace musa {

TexturePtr SceneBuilder::textureAt(const Props &parent, const json &v, const JsonPath &at) {
    if (v.is_object()) {
        Props tp(v, parent.sourcePtr(), at);
        return textureRegistry().create(tp, *this);
    }
    Vec3f c = parent.toVec3(v, at);
    return std::make_shared<ConstantTexture>(Color3(c.x, c.y, c.z));
}

namespace {
/// The entry `name` of a named list, or a located error with the nearest name.
template <class Map>
const typename Map::mapped_type &findNamed(const Map &map, const Props &p, const JsonPath &at, const std::string &name,
                                           const char *kind, const char *list) {
    auto it = map.find(name);
    if (it == map.end()) {
        std::vector<std::string> names;
        for (auto &entry : map) names.push_back(entry.first);
        p.failAt(at, std::string("no ") + kind + " named \"" + name + "\" in \"" + list + "\"" + didYouMean(name, names));
    }
    return it->second;
}
}  // namespace

TexturePtr SceneBuilder::texture(const Props &p, Keys keys, Color3 def) {
    const json *v = p.find(keys);
    if (!v) return std::make_shared<ConstantTexture>(def);
    return textureAt(p, *v, p.pathOf(p.keyOf(keys)));
}

MaterialPtr SceneBuilder::material(const Props &p, Keys keys, MaterialPtr def) {
    const json *v = p.find(keys);
    if (!v) return def;
    JsonPath at = p.pathOf(p.keyOf(keys));
    if (v->is_string()) return findNamed(namedMaterials, p, at, v->get<std::string>(), "material", "materials");
    if (v->is_object()) {
        Props mp(*v, p.sourcePtr(), at);
        return createMaterial(mp);
    }
    p.failAt(at, "expected a material name or an object with \"type\", got " + describeJson(*v));
}

MaterialPtr SceneBuilder::createMaterial(const Props &mp) {
    Media media;
    if (mp.isObject()) {
        media.interior = medium(mp, {"interior", "interior_medium"});
        media.exterior = medium(mp, {"exterior", "exterior_medium"});
    }
    MaterialPtr m = materialRegistry().create(mp, *this);
    if (media.interior || media.exterior) materialMedia[m.get()] = media;
    return m;
}

const Medium *SceneBuilder::keepMedium(MediumPtr m, const Props &origin) {
    allMedia.push_back(std::move(m));
    mediumOrigins.emplace_back(allMedia.back().get(), origin);
    return allMedia.back().get();
}

const Medium *SceneBuilder::medium(const Props &p, Keys keys) {
    const json *v = p.find(keys);
    if (!v) return nullptr;
    JsonPath at = p.pathOf(p.keyOf(keys));
    if (v->is_string()) return findNamed(namedMedia, p, at, v->get<std::string>(), "medium", "media").get();
    if (v->is_object()) {
        Props mp(*v, p.sourcePtr(), at);
        return keepMedium(mediumRegistry().create(mp, *this), mp);
    }
    p.failAt(at, "expected a medium name or an object, got " + describeJson(*v));
}

void SceneBuilder::provideImage(const std::string &name, bool raw, std::shared_ptr<const Image> img) {
    if (name.find('#') == std::string::npos) throw std::logic_error("a provided image's name must hold a '#'");
    images_[name + (raw ? "#raw" : "")] = std::move(img);
}

std::shared_ptr<const Image> SceneBuilder::imageFile(const std::string &resolved, bool raw) {
    std::string key = resolved + (raw ? "#raw" : "");
    auto it = images_.find(key);
    if (it != images_.end()) return it->second;
    source->uses(resolved);
    auto img = std::make_shared<const Image>(Image::read(resolved, raw));
    images_[key] = img;
    return img;
}

std::shared_ptr<const Image> SceneBuilder::image(const Props &p, Keys keys, bool raw) {
    std::string written = p.getString(keys);
    auto provided = images_.find(written + (raw ? "#raw" : ""));  // (by a name no file has)
    if (provided != images_.end() && written.find('#') != std::string::npos) return provided->second;
    std::string resolved = source->resolve(written).string();
    if (!std::filesystem::exists(resolved))
        p.fail("file \"" + written + "\" not found (looked for " + resolved + ")", keys);
    try {
        return imageFile(resolved, raw);
    } catch (const std::runtime_error &e) {
        p.fail(std::string("cannot read image \"") + written + "\": " + e.what(), keys);
    }
}

}  // namespace musa
