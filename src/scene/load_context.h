// State shared while one scene file is turned into objects: named materials,
// loaded images, and the helpers that read texture- and material-valued keys.
#pragma once
#include <map>
#include <memory>
#include <string>
#include "core/image.h"
#include "media/medium.h"
#include "scene/props.h"

namespace musa {

class Texture;
class Material;
using TexturePtr = std::shared_ptr<const Texture>;
using MaterialPtr = std::shared_ptr<const Material>;

struct SharedMesh;  // shapes/surfaces.cpp: an OBJ file read once for all its uses

class LoadContext {
public:
    explicit LoadContext(std::shared_ptr<SceneSource> src) : source(std::move(src)) {}

    std::shared_ptr<SceneSource> source;
    std::map<std::string, MaterialPtr> namedMaterials;
    MaterialPtr defaultMaterial;
    std::map<std::string, MediumPtr> namedMedia;
    std::vector<MediumPtr> allMedia;  ///< every medium created (the scene keeps them alive)
    /// Each medium with the object it was read from, for the checks made once the scene's
    /// size is known (the loader's checkMediaResolvable).
    std::vector<std::pair<const Medium *, Props>> mediumOrigins;
    /// Keeps a medium read from `origin` (a value of the scene file, which outlives the
    /// load) and returns it.
    const Medium *keepMedium(MediumPtr m, const Props &origin);
    const Medium *haze = nullptr;     ///< the scene-wide medium ("medium" at the top level)

    /// A medium parameter: a string names an entry of "media", an object is inline.
    /// nullptr when absent.
    const Medium *medium(const Props &p, Keys keys);

    /// A colour parameter: a number or array is a constant, an object with "type" a texture.
    TexturePtr texture(const Props &p, Keys keys, Color3 def);
    /// Reads a texture at a value already found (e.g. array element).
    TexturePtr textureAt(const Props &parent, const json &v, const JsonPath &at);
    /// A material parameter: a string names an entry of "materials", an object is inline.
    /// Returns `def` when absent.
    MaterialPtr material(const Props &p, Keys keys, MaterialPtr def);

    /// A material from its object, and the media it names (darts' exporter writes a
    /// shape's `interior medium` and `exterior medium` in its material).
    MaterialPtr createMaterial(const Props &mp);
    struct Media {
        const Medium *interior = nullptr, *exterior = nullptr;
    };
    /// The media a material's object named, for the surfaces that use it.
    std::map<const Material *, Media> materialMedia;

    /// How many "mesh" surfaces name each OBJ file (resolved path): a file used more than
    /// once is read once, and its uses are instances of it (unless the accelerator's
    /// "instancing" is false).
    std::map<std::string, int> meshFileUses;
    bool instancing = true;
    std::map<std::string, std::shared_ptr<SharedMesh>> sharedMeshes;

    /// Loads (once) an image named in the scene; errors give the path as written and resolved.
    std::shared_ptr<const Image> image(const Props &p, Keys keys, bool raw);
    std::shared_ptr<const Image> imageFile(const std::string &resolved, bool raw);

private:
    std::map<std::string, std::shared_ptr<const Image>> images_;
};

}  // namespace musa
