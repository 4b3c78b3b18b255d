#include "params/load_context.h"
#include "textures/registry.h"
#include "textures/constant.h"
#include "textures/factories.h"

namespace musa {

TextureBuildPtr createConstantTexture(const Props &p, LoadContext &) {
    return std::make_shared<ConstantTexture>(p.getColor({"color", "value"}, Color3(1)));
}

namespace {
// Wraps a factory with the placement every texture accepts: darts 2021 "transform",
// or 2022 "mapping": {"type": "transform", "transform": ...}.
Registry<const Texture>::Factory placed(TextureBuildPtr (*f)(const Props &, LoadContext &)) {
    return [f](const Props &p, LoadContext &ctx) -> std::shared_ptr<const Texture> {
        TextureBuildPtr t = f(p, ctx);
        Transform place = p.getTransform({"transform"});
        if (p.has({"mapping"})) {
            Props m = p.child({"mapping"});
            std::string type = m.type("transform");
            if (type != "transform")
                m.failAt(m.pathOf("type"), "unknown mapping type \"" + type + "\" (expected \"transform\")");
            place = m.getTransform({"transform"}) * place;
            m.checkUnused();
        }
        t->setPlacement(place);
        return t;
    };
}
}  // namespace

const Registry<const Texture> &textureRegistry() {
    static const Registry<const Texture> r = [] {
        Registry<const Texture> reg("texture");
        reg.add({"constant"}, placed(createConstantTexture));
        reg.add({"checker"}, placed(createCheckerTexture));
        reg.add({"checkerboard"}, placed(createCheckerboardTexture));
        reg.add({"marble"}, placed(createMarbleTexture));
        reg.add({"image", "bitmap"}, placed(createImageTexture));
        reg.add({"fresnel"}, placed(createFresnelTexture));
        reg.add({"noise", "perlin"}, placed(createNoiseTexture));
        reg.add({"fbm"}, placed(createFbmTexture));
        reg.add({"turbulence"}, placed(createTurbulenceTexture));
        reg.add({"wood"}, placed(createWoodTexture));
        reg.add({"mix", "blend"}, placed(createMixTexture));
        reg.add({"vertex_color"}, placed(createVertexColorTexture));
        reg.add({"scale", "product"}, placed(createScaleTexture));
        return reg;
    }();
    return r;
}

}  // namespace musa
