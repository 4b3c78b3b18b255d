// The bad-input suite (tests/bad-inputs/, written by make_cases.py): every scene fails
// to load with one line that names the problem, never a crash.
#include <gtest/gtest.h>
#include <fstream>
#include "tests/helpers.h"

using namespace musa;

namespace {
struct Case {
    std::string file, expect;
};
std::vector<Case> readCases() {
    std::vector<Case> r;
    std::ifstream in(std::string(MUSA_SOURCE_DIR) + "/tests/bad-inputs/expected.tsv");
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        auto tab = line.find('\t');
        r.push_back({line.substr(0, tab), line.substr(tab + 1)});
    }
    return r;
}
}  // namespace

TEST(BadInputs, EveryCaseFailsWithItsMessage) {
    auto cases = readCases();
    ASSERT_GE(cases.size(), 60u);
    for (const auto &c : cases) {
        std::string path = std::string(MUSA_SOURCE_DIR) + "/tests/bad-inputs/" + c.file;
        try {
            loadScene(path, {false});
            ADD_FAILURE() << c.file << ": loaded without an error";
        } catch (const SceneError &e) {
            std::string m = e.what();
            EXPECT_NE(m.find(c.expect), std::string::npos) << c.file << ": got \"" << m << "\"";
            EXPECT_EQ(m.find('\n'), std::string::npos) << c.file << ": not one line: " << m;
        } catch (const std::exception &e) {
            ADD_FAILURE() << c.file << ": not a SceneError: " << e.what();
        }
    }
}
