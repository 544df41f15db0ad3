// Test support: the numbers of a parameter of the first shape in a real pbrt file, read by the
// real parser (so shape tests run on exactly what pbrt reads).
#pragma once

#include <string>
#include <vector>

#include "core/scene/parser.h"

namespace pbrt::testing {

inline std::vector<double> firstShapeNumbers(const std::string& path, const std::string& name) {
    Diagnostics quiet([](const std::string&) {});
    SceneDescription scene = parseSceneFile(path, quiet);
    if (scene.shapes.empty()) return {};
    const Param* p = scene.shapes.front().params.find(name);
    return p ? p->numbers : std::vector<double>{};
}

}  // namespace pbrt::testing
