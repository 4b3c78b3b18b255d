// The layering rule of DEVELOPERS.md ("Layers"), checked on the include lines of src/
// and app/: a folder includes only folders of lower layers (and itself), so the
// folder graph has no cycle and a type never includes the loader that creates it. The
// stack is read from DEVELOPERS.md's ```layers block, so the rule is stated once.
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = MUSA_SOURCE_DIR;

/// Folder -> layer, from the lines "N  folder folder ..." of the ```layers block.
std::map<std::string, int> readLayers(const std::string &developersMd) {
    std::map<std::string, int> layers;
    std::istringstream in(developersMd);
    std::string line;
    bool inBlock = false;
    while (std::getline(in, line)) {
        if (!inBlock) {
            inBlock = line.rfind("```layers", 0) == 0;
            continue;
        }
        if (line.rfind("```", 0) == 0) break;
        std::istringstream words(line);
        int layer;
        if (!(words >> layer)) continue;
        std::string folder;
        while (words >> folder) layers[folder] = layer;
    }
    return layers;
}

struct Include {
    std::string file, from, to;  // the including file, its folder, the included folder
};

/// Every "folder/file.h" include of src/ and app/ that names another folder.
std::vector<Include> crossFolderIncludes() {
    std::vector<Include> out;
    std::regex inc(R"(^\s*#\s*include\s+"([^"/]+)/[^"]+")");
    for (const char *top : {"src", "app"}) {
        for (const auto &e : fs::recursive_directory_iterator(kRoot / top)) {
            if (!e.is_regular_file()) continue;
            std::string ext = e.path().extension().string();
            if (ext != ".h" && ext != ".cpp") continue;
            fs::path rel = fs::relative(e.path(), kRoot);
            std::string from = std::string(top) == "app" ? "app" : rel.begin()->string() == "src" ? std::next(rel.begin())->string() : "";
            std::ifstream f(e.path());
            std::string line;
            std::smatch m;
            while (std::getline(f, line))
                if (std::regex_search(line, m, inc) && m[1].str() != from) out.push_back({rel.string(), from, m[1].str()});
        }
    }
    return out;
}

/// The violations of the rule among `includes`, one line each.
std::vector<std::string> violations(const std::map<std::string, int> &layers, const std::vector<Include> &includes) {
    std::vector<std::string> bad;
    for (const Include &i : includes) {
        auto from = layers.find(i.from), to = layers.find(i.to);
        if (from == layers.end()) bad.push_back(i.file + ": folder \"" + i.from + "\" is in no layer of DEVELOPERS.md");
        else if (to == layers.end()) bad.push_back(i.file + ": includes \"" + i.to + "/\", which is in no layer");
        else if (to->second >= from->second)
            bad.push_back(i.file + ": " + i.from + " (layer " + std::to_string(from->second) + ") includes " + i.to +
                          " (layer " + std::to_string(to->second) + ")" +
                          (to->second == from->second ? ", a folder of the same layer" : ", a layer above it"));
    }
    return bad;
}

std::string developersMd() {
    std::ifstream f(kRoot / "DEVELOPERS.md");
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace

TEST(Layering, EveryFolderIsInALayer) {
    std::map<std::string, int> layers = readLayers(developersMd());
    ASSERT_GE(layers.size(), 10u) << "no ```layers block in DEVELOPERS.md";
    for (const auto &e : fs::directory_iterator(kRoot / "src"))
        if (e.is_directory()) {
            EXPECT_TRUE(layers.count(e.path().filename().string())) << e.path() << " is in no layer";
        }
    EXPECT_TRUE(layers.count("app"));
}

TEST(Layering, IncludesPointOnlyDownTheStack) {
    std::map<std::string, int> layers = readLayers(developersMd());
    std::vector<Include> includes = crossFolderIncludes();
    ASSERT_GT(includes.size(), 100u);
    for (const std::string &v : violations(layers, includes)) ADD_FAILURE() << v;
}

// The check itself: an include up the stack, one between folders of one layer (a cycle
// needs one of the two) and one from a folder outside the stack are each caught.
TEST(Layering, CatchesIncludesUpTheStackAndAcrossALayer) {
    std::map<std::string, int> layers = readLayers("```layers\n0 core\n1 params\n2 materials media\n3 loader\n```\n");
    ASSERT_EQ(layers.size(), 5u);
    EXPECT_TRUE(violations(layers, {{"src/loader/a.cpp", "loader", "materials"}, {"src/media/b.h", "media", "core"}}).empty());
    EXPECT_EQ(violations(layers, {{"src/materials/a.cpp", "materials", "loader"}}).size(), 1u);
    EXPECT_EQ(violations(layers, {{"src/media/a.cpp", "media", "materials"}}).size(), 1u);
    EXPECT_EQ(violations(layers, {{"src/stray/a.cpp", "stray", "core"}}).size(), 1u);
}
