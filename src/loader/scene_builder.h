// State shared while one scene file is turned into objects: the named materials and
// media, loaded images, OBJ files read once for all their uses. Implements the
// LoadContext the type factories resolve their references through.
#pragma once
#include <list>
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
    /// An image that is not a file of its own (one a glTF file embeds) under a name its
    /// textures' "filename" gives, so the image texture reads it as it reads files. The
    /// name holds a '#' ("model.glb#images[2]"), which keeps it apart from files and out of
    /// the scene's list of files.
    void provideImage(const std::string &name, bool raw, std::shared_ptr<const Image> img);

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
    /// Spheres as Embree's own point spheres, not musa's analytic ones (the accelerator's
    /// "spheres": "embree").
    bool embreeSpheres = false;
    std::map<std::string, std::shared_ptr<SharedMesh>> sharedMeshes;
    /// JSON that importers made for the factories (a glTF file's materials and lights):
    /// kept for the scene's load, as Props point into it.
    std::list<json> madeJson;

private:
    std::map<std::string, std::shared_ptr<const Image>> images_;
};

}  // namespace musa
