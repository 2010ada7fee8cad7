// README.md's "Command line" block is the synopsis -help prints, so the two cannot drift when
// a flag is added (scene_grammar_test.cpp does the same for the scene's rules).
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "raytracer/command_line.h"

namespace rt {
namespace {

std::string readme() {
    std::ifstream in(std::string(RAYTRACER_SOURCE_DIR) + "/README.md", std::ios::binary);
    EXPECT_TRUE(in);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// Runs of whitespace as one space: the two align their continuation lines differently.
std::string squeezed(const std::string& text) {
    return std::regex_replace(text, std::regex("\\s+"), " ");
}

TEST(ReadmeSynopsis, IsTheSynopsisThatHelpPrints) {
    const std::string text = readme();
    const size_t section = text.find("\n## Command line\n");
    ASSERT_NE(section, std::string::npos);
    const size_t open = text.find("```\n", section);
    ASSERT_NE(open, std::string::npos);
    const size_t close = text.find("```", open + 4);
    ASSERT_NE(close, std::string::npos);
    const std::string inReadme = text.substr(open + 4, close - open - 4);

    const std::string usage = usageText();
    ASSERT_EQ(usage.rfind("usage: ", 0), 0u);
    const std::string synopsis = usage.substr(7, usage.find("Renders a") - 7);
    EXPECT_EQ(squeezed(inReadme), squeezed(synopsis)) << "README.md's block:\n" << inReadme;
}

}  // namespace
}  // namespace rt
