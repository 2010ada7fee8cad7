#pragma once
// What the tests of long runs of plain blocks share (sphere_run_test, quadric_run_test): a
// scene whose one group holds a long run, and the parse error a text gives.

#include <functional>
#include <string>

#include "raytracer/diagnostics.h"
#include "raytracer/scene_parser.h"

namespace rt::test {

// A scene of `items` objects in one group of numObjects, one per line from line 6 (object k
// on line runLineOf(k), a MaterialIndex of the three materials before every seventh), object
// k's text itemText(k), but oddText for object `odd`.
inline std::string runScene(int numObjects, int items, const std::function<std::string(int)>& itemText,
                            int odd = -1, const std::string& oddText = "") {
    std::string s =
        "OrthographicCamera { center 0 0 10 direction 0 0 -1 up 0 1 0 size 5 }\n"
        "Materials { numMaterials 3 Material { } Material { } Material { } }\n"
        "Background { color 0 0 0 }\n"
        "Group {\n"
        "numObjects " + std::to_string(numObjects) + "\n";
    for (int k = 0; k < items; ++k) {
        if (k % 7 == 0) s += "MaterialIndex " + std::to_string(k / 7 % 3) + "\n";
        s += (k == odd ? oddText : itemText(k)) + "\n";
    }
    return s + "}\n";
}

// The line of runScene's object k.
inline int runLineOf(int k) { return 6 + k + k / 7 + 1; }

// The parse error of text (named s.txt), or "(parsed)".
inline std::string parseErrorOf(const std::string& text) {
    try {
        parseScene(text, "s.txt");
    } catch (const ParseError& e) {
        return e.what();
    }
    return "(parsed)";
}

}  // namespace rt::test
