// The scene description: plain data produced by the scene builder and consumed by the loader.
//
// Nothing here is built: plugins are names with parameters, materials/lights/textures are kept
// as descriptions (created only if a shading integrator asks), shapes are parameters plus their
// transform. Every entry remembers where it was written.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/geometry/transform.h"
#include "core/runtime/error.h"
#include "core/scene/params.h"

namespace pbrt {

// One plugin choice: `Camera "perspective" "float fov" 45` etc.
struct PluginSpec {
    std::string name;  // as written; empty if the scene did not name one (use the default)
    ParamSet params;
    SourceLocation location;  // of the directive
    std::string directive;    // "Camera", "SurfaceIntegrator", "Integrator", ...
    bool given() const { return !name.empty(); }
};

struct CameraSpec : PluginSpec {
    Mat4 cameraToWorld{1.0};     // inverse of the CTM at the Camera directive
    Mat4 cameraToWorldEnd{1.0};  // with ActiveTransform EndTime (motion; not simulated)
};

// A shape as written, with its object-to-world transform at the time.
struct ShapeDesc {
    std::string type;  // "trianglemesh", "plymesh", "sphere", ...
    ParamSet params;
    Mat4 objectToWorld{1.0};
    Mat4 objectToWorldEnd{1.0};  // differs only under ActiveTransform (motion)
    bool reverseOrientation = false;
    int material = -1;   // index into SceneDescription::materials, -1 = default
    int areaLight = -1;  // index into SceneDescription::areaLights, -1 = none
    std::string insideMedium, outsideMedium;
    SourceLocation location;
    std::string baseDirectory;  // directory of the file it was written in (for plymesh paths)
};

struct MaterialDesc {
    std::string type;  // "matte", "plastic", ... ("interface"/"" for none)
    std::string name;  // for MakeNamedMaterial; empty for anonymous Material
    ParamSet params;
    SourceLocation location;
    std::string baseDirectory;  // for file parameters (measured BRDFs)
};

struct TextureDesc {
    std::string name;
    std::string valueType;  // "float", "spectrum"/"color"
    std::string className;  // "imagemap", "checkerboard", ...
    ParamSet params;
    Mat4 objectToWorld{1.0};
    SourceLocation location;
    std::string baseDirectory;
};

struct LightDesc {
    std::string type;
    ParamSet params;
    Mat4 lightToWorld{1.0};
    SourceLocation location;
    std::string baseDirectory;
};

struct MediumDesc {
    std::string name;  // empty for a v2 Volume directive
    std::string type;
    ParamSet params;
    Mat4 mediumToWorld{1.0};
    SourceLocation location;
};

struct InstanceDesc {
    std::string objectName;
    Mat4 instanceToWorld{1.0};
    SourceLocation location;
};

struct SceneDescription {
    // Plugin choices (name empty = not named; the loader picks the default).
    CameraSpec camera;
    PluginSpec sampler, film, surfaceIntegrator, volumeIntegrator, renderer, accelerator,
        pixelFilter;

    std::vector<ShapeDesc> shapes;                          // world shapes, in file order
    std::map<std::string, std::vector<ShapeDesc>> objects;  // ObjectBegin/End, object space
    std::vector<InstanceDesc> instances;

    std::vector<MaterialDesc> materials;        // anonymous and named, in file order
    std::map<std::string, int> namedMaterials;  // name -> index into materials
    std::vector<TextureDesc> textures;
    std::vector<LightDesc> lights;
    std::vector<LightDesc> areaLights;  // AreaLightSource; shapes refer to them by index
    std::vector<MediumDesc> media;      // MakeNamedMedium and Volume
    std::vector<Param> options;         // Option directives (v4)
    std::string colorSpace;             // ColorSpace (v4); kept, not used
    double transformStartTime = 0, transformEndTime = 1;  // TransformTimes

    std::vector<std::string> filesRead;  // every scene file opened, in order
    SourceLocation worldBegin;           // where WorldBegin was (invalid if absent)
};

}  // namespace pbrt
