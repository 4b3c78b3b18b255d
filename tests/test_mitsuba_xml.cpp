// The Mitsuba 3 XML importer: what it maps (parameters, includes, refs, transforms,
// defaults) and how it refuses what it cannot read, with the XML file, line and column.
// (Its images against Mitsuba 3's own: python/tests/test_against_mitsuba.py.)
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include "cameras/camera.h"
#include "loader/loader.h"
#include "render/renderer.h"
#include "samplers/sampler.h"
#include "tests/helpers.h"

using namespace musa;

namespace {

const char *kScene = R"(<scene version="3.0.0">
    <default name="spp" value="8"/>
    <default name="albedo" value="0.5"/>
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 1, 4" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm"><integer name="width" value="40"/><integer name="height" value="30"/></film>
    </sensor>
    <bsdf type="diffuse" id="grey"><rgb name="reflectance" value="$albedo"/></bsdf>
    <shape type="rectangle" id="floor">
        <transform name="to_world"><scale value="5"/><rotate x="1" angle="-90"/></transform>
        <ref id="grey"/>
    </shape>
    <shape type="sphere"><point name="center" x="0" y="0.5" z="0"/><float name="radius" value="0.5"/>
        <bsdf type="roughconductor"><string name="material" value="Cu"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><rotate x="1" angle="90"/><translate y="3"/></transform>
        <emitter type="area"><rgb name="radiance" value="5"/></emitter>
    </shape>
</scene>
)";

std::string writeTemp(const std::string &name, const std::string &text) {
    auto dir = std::filesystem::temp_directory_path() / ("musa_xml_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
}

std::string errorOf(const std::string &text, const std::string &name = "bad.xml") {
    try {
        loadScene(writeTemp(name, text), {false});
    } catch (const SceneError &e) {
        return e.what();
    }
    return "";
}

std::string replaced(std::string text, const std::string &from, const std::string &to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

}  // namespace

TEST(MitsubaXml, MapsTheSceneWithItsDefaultsAndParameters) {
    auto s = loadScene(writeTemp("scene.xml", kScene), {false});
    EXPECT_EQ(s->camera.width(), 40);
    EXPECT_EQ(s->camera.height(), 30);
    EXPECT_EQ(s->sampler->samplesPerPixel(), 8);  // the <default> of $spp
    EXPECT_EQ(s->shapes.size(), 3u);
    EXPECT_EQ(s->lights.size(), 1u);
    // The camera looks from (0, 1, 4) toward the target: its centre ray goes along -z, down.
    Ray r = s->camera.generateRay(Vec2f(20, 15), Vec2f(0.5f, 0.5f));
    EXPECT_NEAR(r.o.z, 4, 1e-4);
    EXPECT_LT(r.d.z, -0.9);
    EXPECT_LT(r.d.y, 0);
    // A -D parameter wins over the <default>.
    LoadOptions opts{false};
    opts.parameters["spp"] = "3";
    auto t = loadScene(writeTemp("scene.xml", kScene), opts);
    EXPECT_EQ(t->sampler->samplesPerPixel(), 3);
    RenderSettings o;
    o.quiet = true;
    RenderStats st;
    Image img = render(t, o, st);
    double sum = 0;
    for (const Color3 &c : img.pixels()) sum += c.r + c.g + c.b;
    EXPECT_GT(sum, 0);
}

TEST(MitsubaXml, IncludesAndRefs) {
    writeTemp("part.xml", R"(<scene version="3.0.0">
        <bsdf type="dielectric" id="glass"/>
        <shape type="disk"><ref id="glass"/></shape>
    </scene>)");
    auto s = loadScene(writeTemp("main.xml", replaced(kScene, "</scene>", "<include filename=\"part.xml\"/></scene>")),
                       {false});
    EXPECT_EQ(s->shapes.size(), 4u);
}

TEST(MitsubaXml, RefusesWhatItCannotReadWithTheLine) {
    // Malformed XML.
    EXPECT_NE(errorOf("<scene version=\"3.0.0\"><shape type=\"sphere\"></scene>").find("bad.xml:1:"), std::string::npos);
    // An unknown BSDF type: the line of its element and the nearest supported name.
    std::string e = errorOf(replaced(kScene, "type=\"roughconductor\"", "type=\"roughconductr\""));
    EXPECT_NE(e.find("bad.xml:17:"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean \"roughconductor\""), std::string::npos) << e;
    // An unknown element, an unknown shape property, a parameter without a value.
    EXPECT_NE(errorOf(replaced(kScene, "</scene>", "<shapes type=\"sphere\"/></scene>")).find("unknown element <shapes>"),
              std::string::npos);
    e = errorOf(replaced(kScene, "<float name=\"radius\"", "<float name=\"radias\""));
    EXPECT_NE(e.find("bad.xml:16:"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean \"radius\""), std::string::npos) << e;
    EXPECT_NE(errorOf(replaced(kScene, "value=\"$spp\"", "value=\"$samples\"")).find("no value for $samples"),
              std::string::npos);
    // A bad value that musa's own loader finds is placed at the XML element it came from.
    e = errorOf(replaced(kScene, "<string name=\"material\" value=\"Cu\"/>", "<string name=\"material\" value=\"Cux\"/>"));
    EXPECT_NE(e.find("bad.xml:17:"), std::string::npos) << e;
    EXPECT_NE(e.find("unknown conductor"), std::string::npos) << e;
    // A <ref> to itself, an <include> of itself, a missing id.
    e = errorOf(replaced(kScene, "<bsdf type=\"diffuse\" id=\"grey\">",
                         "<bsdf type=\"twosided\" id=\"grey\"><ref id=\"grey\"/></bsdf><bsdf type=\"diffuse\" id=\"x\">"));
    EXPECT_NE(e.find("refers to itself"), std::string::npos) << e;
    e = errorOf(replaced(kScene, "</scene>", "<include filename=\"loop.xml\"/></scene>"), "loop.xml");
    EXPECT_NE(e.find("includes itself"), std::string::npos) << e;
    EXPECT_NE(errorOf(replaced(kScene, "<ref id=\"grey\"/>", "<ref id=\"gray\"/>")).find("no element has id \"gray\""),
              std::string::npos);
    // No sensor; a spectrum of wavelengths; an old version.
    EXPECT_NE(errorOf("<scene version=\"3.0.0\"/>").find("no <sensor>"), std::string::npos);
    EXPECT_NE(errorOf(replaced(kScene, "<rgb name=\"reflectance\" value=\"$albedo\"/>",
                               "<spectrum name=\"reflectance\" value=\"400:0.1, 700:0.9\"/>"))
                  .find("musa renders in RGB"),
              std::string::npos);
    EXPECT_NE(errorOf(replaced(kScene, "version=\"3.0.0\"", "version=\"0.6.0\"")).find("scene version 0.6.0"),
              std::string::npos);
}

TEST(MitsubaXml, ReadsLightsSensorsGroupsAndMedia) {
    // The example scenes of these elements (checked against Mitsuba 3 in
    // python/tests/test_against_mitsuba.py) load as what they mean.
    const std::string dir = std::string(MUSA_SOURCE_DIR) + "/scenes/mitsuba/";
    auto lights = loadScene(dir + "lights.xml", {false});
    EXPECT_EQ(lights->lights.size(), 3u + 0u);  // the envmap, the directional, the spot
    EXPECT_TRUE(lights->environment != nullptr);
    auto ortho = loadScene(dir + "ortho.xml", {false});
    Ray a = ortho->camera.generateRay(Vec2f(0, 0), Vec2f(0.5f, 0.5f)), b = ortho->camera.generateRay(Vec2f(1, 0), Vec2f(0.5f, 0.5f));
    EXPECT_NEAR(dot(a.d, b.d), 1, 1e-6);  // parallel rays
    // x spans 2 units of camera space, scaled by 1.3: 2.6 across 320 pixels.
    EXPECT_NEAR(length(b.o - a.o), 2.6 / 320, 1e-4);
    auto layers = loadScene(dir + "layers.xml", {false});
    EXPECT_EQ(layers->shapes.size(), 2u + 2u * 7u + 2u);  // light, floor; two instances of sphere + cube; two panes
    auto media = loadScene(dir + "medium.xml", {false});
    EXPECT_EQ(media->media.size(), 2u);  // one per medium, however many faces bound it
}

TEST(MitsubaXml, RefusesMalformedGroupsBsdfsAndMedia) {
    EXPECT_NE(errorOf(replaced(kScene, "</scene>", "<shape type=\"instance\"/></scene>")).find("needs a <ref> to a shapegroup"),
              std::string::npos);
    EXPECT_NE(errorOf(replaced(kScene, "<bsdf type=\"roughconductor\"><string name=\"material\" value=\"Cu\"/></bsdf>",
                               "<bsdf type=\"blendbsdf\"><bsdf type=\"diffuse\"/></bsdf>"))
                  .find("a blendbsdf needs two nested <bsdf>s, got 1"),
              std::string::npos);
    std::string e = errorOf(replaced(kScene, "</scene>",
                                     "<shape type=\"sphere\"><medium type=\"fog\" name=\"interior\"/></shape></scene>"));
    EXPECT_NE(e.find("unsupported medium type \"fog\""), std::string::npos) << e;
    e = errorOf(replaced(kScene, "</scene>",
                         "<shape type=\"sphere\"><medium type=\"heterogeneous\" name=\"interior\"><volume type=\"gridvolume\" "
                         "name=\"sigma_t\"><string name=\"filename\" value=\"cloud.vdb\"/></volume></medium></shape></scene>"));
    EXPECT_NE(e.find("musa reads Mitsuba's .vol grids"), std::string::npos) << e;
    e = errorOf(replaced(kScene, "</scene>", "<emitter type=\"spot\"><float name=\"cutoff_angle\" value=\"120\"/></emitter></scene>"));
    EXPECT_NE(e.find("beam_width <= cutoff_angle <= 90"), std::string::npos) << e;
}
