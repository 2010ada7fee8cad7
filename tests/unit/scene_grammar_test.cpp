// The table of object and camera rules (scene_grammar.h) is the one list of the scene's
// keywords: README.md, the manual page and the fuzzers' dictionary are checked against it
// here, so none of them can drift when a primitive or camera is added.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "raytracer/scene_grammar.h"

namespace rt {
namespace {

std::string readSource(const std::string& relative) {
    std::ifstream in(std::string(RAYTRACER_SOURCE_DIR) + "/" + relative, std::ios::binary);
    EXPECT_TRUE(in) << relative;
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// Runs of whitespace as one space: README and the manual page align their rules in columns.
std::string squeezed(const std::string& text) {
    return std::regex_replace(text, std::regex("\\s+"), " ");
}

// The terminal words of a rule: what the dictionary must hold.
std::set<std::string> keywordsOf(std::string_view grammar) {
    static const std::set<std::string> placeholders{"V", "N", "C", "NAME", "x", "object"};
    std::set<std::string> words;
    const std::string g(grammar);
    const std::string body = g.find(":=") == std::string::npos ? g : g.substr(g.find(":=") + 2);
    const std::regex word("[A-Za-z][A-Za-z0-9_]*");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), word); it != std::sregex_iterator(); ++it)
        if (!placeholders.count(it->str())) words.insert(it->str());
    return words;
}

// The rule's name, left of ":=".
std::string nameOf(std::string_view grammar) {
    const std::string g(grammar);
    return g.substr(0, g.find(" :="));
}

TEST(SceneGrammar, EveryRuleIsFoundByItsKeywordAndNamesItFirst) {
    ASSERT_FALSE(objectRules().empty());
    ASSERT_FALSE(cameraRules().empty());
    for (const ObjectRule* rule : objectRules()) {
        EXPECT_EQ(findObjectRule(rule->keyword), rule);
        EXPECT_EQ(rule->grammar.find(nameOf(rule->grammar) + " := " + std::string(rule->keyword) + " {"), 0u)
            << rule->grammar;
    }
    for (const CameraRule* rule : cameraRules()) {
        EXPECT_EQ(findCameraRule(rule->keyword), rule);
        EXPECT_EQ(rule->grammar.find(std::string(rule->keyword) + " {"), 0u) << rule->grammar;
    }
    EXPECT_EQ(findObjectRule("Sphere "), nullptr);
    EXPECT_EQ(findCameraRule("Group"), nullptr);
}

TEST(SceneGrammar, ReadmeAndManualPageWriteEveryRuleAsTheTableDoes) {
    std::string objectAlternatives = "object := ";
    for (size_t i = 0; i < objectRules().size(); ++i)
        objectAlternatives += (i ? " | " : "") + nameOf(objectRules()[i]->grammar);
    for (const char* file : {"README.md", "man/raytracer.1.in"}) {
        const std::string text = squeezed(readSource(file));
        EXPECT_NE(text.find(objectAlternatives), std::string::npos) << file << " lacks: " << objectAlternatives;
        for (const ObjectRule* rule : objectRules())
            EXPECT_NE(text.find(std::string(rule->grammar)), std::string::npos) << file << " lacks: " << rule->grammar;
        for (const CameraRule* rule : cameraRules())
            EXPECT_NE(text.find(std::string(rule->grammar)), std::string::npos) << file << " lacks: " << rule->grammar;
    }
}

TEST(SceneGrammar, FuzzDictionaryHoldsEveryKeyword) {
    const std::string dictionary = readSource("tests/robustness/fuzz/scene.dict");
    std::set<std::string> keywords;
    for (const ObjectRule* rule : objectRules()) keywords.merge(keywordsOf(rule->grammar));
    for (const CameraRule* rule : cameraRules()) keywords.merge(keywordsOf(rule->grammar));
    EXPECT_TRUE(keywords.count("Sphere") && keywords.count("radius") && keywords.count("Matrix"));
    for (const std::string& k : keywords)
        EXPECT_NE(dictionary.find("=\"" + k + "\"\n"), std::string::npos) << "scene.dict lacks \"" << k << "\"";
}

}  // namespace
}  // namespace rt
