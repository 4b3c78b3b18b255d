// The narrow interface through which a factory resolves what a key of its object
// refers to: a texture, a material, a medium or an image. Types below the loader see
// only this; the loader's SceneBuilder (loader/scene_builder.h) implements it with the
// scene file's named lists, its image cache and the registries.
#pragma once
#include <memory>
#include <string>
#include "core/color.h"
#include "params/props.h"

namespace musa {

class Texture;
class Material;
class Medium;
class Image;
using TexturePtr = std::shared_ptr<const Texture>;
using MaterialPtr = std::shared_ptr<const Material>;

class LoadContext {
public:
    virtual ~LoadContext() = default;

    /// A colour parameter: a number or array is a constant, an object with "type" a texture.
    virtual TexturePtr texture(const Props &p, Keys keys, Color3 def) = 0;
    /// Reads a texture at a value already found (e.g. an array element).
    virtual TexturePtr textureAt(const Props &parent, const json &v, const JsonPath &at) = 0;
    /// A material parameter: a string names an entry of "materials", an object is inline.
    /// Returns `def` when absent.
    virtual MaterialPtr material(const Props &p, Keys keys, MaterialPtr def) = 0;
    /// A medium parameter: a string names an entry of "media", an object is inline.
    /// nullptr when absent. The medium lives as long as the scene.
    virtual const Medium *medium(const Props &p, Keys keys) = 0;
    /// Loads (once) an image named in the scene; errors give the path as written and resolved.
    virtual std::shared_ptr<const Image> image(const Props &p, Keys keys, bool raw) = 0;
    /// An image by its resolved path (e.g. one an OBJ material names), loaded once.
    virtual std::shared_ptr<const Image> imageFile(const std::string &resolved, bool raw) = 0;
};

}  // namespace musa
