// State shared while one scene file is turned into objects: the named materials and
// media, loaded images, OBJ files read once for all their uses. Implements the
// LoadContext the type factories resolve their references through.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>
#include "core/image.h"
#include "media/medium.h"
#include "params/load_context.h"

namespace musa {

struct SharedMesh;  // loader/surfaces.cpp: an OBJ file read once for all its uses

class SceneBuilder final : public LoadContext {
public:
    explicit SceneBuilder(std::shared_ptr<SceneSource> src) : source(std::move(src)) {}

    TexturePtr texture(const Props &p, Keys keys, Color3 def) override;
    TexturePtr textureAt(const Props &parent, const json &v, const JsonPath &at) override;
    MaterialPtr material(const Props &p, Keys keys, MaterialPtr def) override;
    const Medium *medium(const Props &p, Keys keys) override;
    std::shared_ptr<const Image> image(const Props &p, Keys keys, bool raw) override;
    std::shared_ptr<const Image> imageFile(const std::string &resolved, bool raw) override;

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

private:
    std::map<std::string, std::shared_ptr<const Image>> images_;
};

}  // namespace musa
