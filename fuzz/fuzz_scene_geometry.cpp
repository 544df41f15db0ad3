// libFuzzer target: parsed scenes through buildGeometry (core/scene/shapes.h): triangle meshes with
// arbitrary indices, bilinear meshes, loop subdivision, spheres and disks with odd parameters,
// objects and instances, degenerate and non-finite transforms, plymesh files in the sandbox.
//
// Inputs are scene text (the same seeds as fuzz_scene_parser). Parsing or building may fail only
// with a SceneError (or another std::exception); a crash, a sanitizer report, a hang or runaway
// memory is a bug. Tessellation is coarse, and scenes asking for more than 4 levels of loop
// subdivision are skipped, so that one input stays fast. Files: the sandbox of fuzz_common.h.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "core/runtime/error.h"
#include "core/scene/parser.h"
#include "core/scene/shapes.h"
#include "fuzz_common.h"

namespace {

bool tooExpensive(const pbrt::ShapeDesc& shape) {
    if (shape.type != "loopsubdiv") return false;
    try {
        return shape.params.getInt("levels", 3) > 4 || shape.params.getInt("nlevels", 3) > 4;
    } catch (const std::exception&) {
        return false;  // a bad parameter: buildGeometry reports it
    }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    pbrt_fuzz::enterSandbox();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    if (pbrt_fuzz::mayEscapeSandbox(text)) return 0;
    pbrt::Diagnostics diag([](const std::string&) {});
    try {
        const pbrt::SceneDescription scene = pbrt::parseSceneString(text, "fuzz.pbrt", diag);
        for (const pbrt::ShapeDesc& s : scene.shapes)
            if (tooExpensive(s)) return 0;
        for (const auto& object : scene.objects)
            for (const pbrt::ShapeDesc& s : object.second)
                if (tooExpensive(s)) return 0;
        pbrt::GeometryBuildOptions options;
        options.sphereRings = 6;
        options.sphereSegments = 8;
        options.diskSegments = 8;
        const pbrt::Geometry geometry = pbrt::buildGeometry(scene, diag, nullptr, options);
        (void)geometry;
    } catch (const pbrt::SceneError&) {
    } catch (const std::exception& e) {
        pbrt_fuzz::otherException(e);
    }
    return 0;
}
