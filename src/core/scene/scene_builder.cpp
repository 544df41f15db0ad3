#include "core/scene/scene_builder.h"

#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace pbrt {

namespace {

bool allFinite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Bounds on what a small file can make the builder hold. Every open block saves a copy of the
// graphics state, Attribute defaults included, and every shape, light, material, texture and
// medium gets a copy of its defaults: 100 MB of AttributeBegin, or a 2 MB default saved by
// 10000 blocks or shapes, would otherwise take tens of gigabytes.
constexpr size_t kMaxBlockDepth = 100000;
constexpr uint64_t kMaxDefaultsBytes = uint64_t(64) << 10;        // per Attribute target
constexpr uint64_t kMaxSavedDefaultsBytes = uint64_t(256) << 20;  // depth x defaults

// About the memory a parameter set takes.
uint64_t approximateBytes(const ParamSet& set) {
    uint64_t bytes = 0;
    for (const Param& p : set.params()) {
        bytes += sizeof(Param) + p.name.size() + p.typeName.size() +
                 sizeof(double) * p.numbers.size() + p.bools.size() / 8;
        for (const std::string& s : p.strings) bytes += sizeof(std::string) + s.size();
    }
    return bytes;
}

}  // namespace

SceneBuilder::SceneBuilder(Diagnostics& diag) : diag_(diag) {}

const char* SceneBuilder::beginName(BlockKind kind) {
    switch (kind) {
        case BlockKind::Attribute:
            return "AttributeBegin";
        case BlockKind::Transform:
            return "TransformBegin";
        case BlockKind::Object:
            return "ObjectBegin";
    }
    return "?";
}

const char* SceneBuilder::endName(BlockKind kind) {
    switch (kind) {
        case BlockKind::Attribute:
            return "AttributeEnd";
        case BlockKind::Transform:
            return "TransformEnd";
        case BlockKind::Object:
            return "ObjectEnd";
    }
    return "?";
}

// --- helpers ---------------------------------------------------------------------------------

template <typename F>
void SceneBuilder::updateTransforms(const SourceLocation& loc, const char* directive, F f) {
    std::array<TransformPair, 2> next = ctm_;
    for (int i = 0; i < 2; ++i) {
        if (!(activeMask_ & (1u << i))) continue;
        next[i] = f(ctm_[i]);
        if (!isFinite(next[i].m))
            throwSceneError(loc, std::string(directive) + ": non-finite transform");
    }
    ctm_ = next;
}

void SceneBuilder::setPlugin(PluginSpec& spec, const char* directive, const std::string& type,
                             ParamSet params, const SourceLocation& loc) {
    requireOptionsBlock(directive, loc);
    spec.name = type;
    spec.params = std::move(params);
    spec.location = loc;
    spec.directive = directive;
}

void SceneBuilder::requireOptionsBlock(const char* directive, const SourceLocation& loc) {
    if (inWorld_)
        diag_.warning(loc, std::string(directive) +
                               " after WorldBegin: pbrt expects it before WorldBegin; accepted");
}

void SceneBuilder::requireWorldBlock(const char* directive, const SourceLocation& loc) {
    if (!inWorld_)
        diag_.warningOnce(std::string("before-world:") + directive, loc,
                          std::string(directive) +
                              " before WorldBegin: pbrt expects it after WorldBegin; accepted");
}

void SceneBuilder::pushBlock(BlockKind kind, const SourceLocation& loc) {
    if (blocks_.size() >= kMaxBlockDepth)
        throwSceneError(loc, std::string(beginName(kind)) + " nested deeper than " +
                                 std::to_string(kMaxBlockDepth) + " blocks");
    if (kind != BlockKind::Transform) {
        const AttributeState& a = attributes_;
        const uint64_t saved =
            approximateBytes(a.shapeDefaults) + approximateBytes(a.lightDefaults) +
            approximateBytes(a.materialDefaults) + approximateBytes(a.mediumDefaults) +
            approximateBytes(a.textureDefaults);
        // Checked against the depth: the copies the stack holds stay within a small multiple
        // of the bound.
        if (saved > 0 && (blocks_.size() + 1) > kMaxSavedDefaultsBytes / saved)
            throwSceneError(loc, std::string(beginName(kind)) + ": " +
                                     std::to_string(blocks_.size() + 1) +
                                     " nested blocks, each saving the " + std::to_string(saved) +
                                     " bytes of the Attribute defaults, would hold more than " +
                                     std::to_string(kMaxSavedDefaultsBytes >> 20) + " MiB");
    }
    Block b;
    b.kind = kind;
    b.location = loc;
    b.ctm = ctm_;
    b.activeMask = activeMask_;
    if (kind != BlockKind::Transform) b.attributes = attributes_;
    blocks_.push_back(std::move(b));
}

void SceneBuilder::popBlock(BlockKind kind, const char* directive, const SourceLocation& loc) {
    const char* begin = beginName(kind);
    if (blocks_.empty())
        throwSceneError(loc, std::string(directive) + " without a matching " + begin);
    Block& b = blocks_.back();
    if (b.kind != kind)
        throwSceneError(loc, std::string(directive) + " does not match the " + beginName(b.kind) +
                                 " at " + b.location.str() + " (expected " + begin + " before it)");
    ctm_ = b.ctm;
    activeMask_ = b.activeMask;
    if (kind != BlockKind::Transform) attributes_ = std::move(b.attributes);
    blocks_.pop_back();
}

void SceneBuilder::warnOpenBlocks() {
    for (auto it = blocks_.rbegin(); it != blocks_.rend(); ++it) {
        diag_.warning(it->location, std::string(beginName(it->kind)) + " without a matching " +
                                        endName(it->kind));
    }
    blocks_.clear();
    inObject_ = false;
    currentObject_.clear();
}

std::string SceneBuilder::takeType(const char* directive, const std::string& name, ParamSet* params,
                                   const SourceLocation& loc) {
    const Param* typeParam = params->find("type");
    if (!typeParam)
        throwSceneError(loc, std::string(directive) + " \"" + name +
                                 "\": missing the \"string type\" parameter");
    std::string type = params->getString("type", "");
    ParamSet rest;
    for (const Param& p : params->params())
        if (p.name != "type") rest.add(p);
    *params = std::move(rest);
    return type;
}

// --- options ---------------------------------------------------------------------------------

void SceneBuilder::option(Param param, const SourceLocation&) {
    for (Param& p : scene_.options) {
        if (p.name == param.name) {
            p = std::move(param);
            return;
        }
    }
    scene_.options.push_back(std::move(param));
}

void SceneBuilder::colorSpace(const std::string& name, const SourceLocation&) {
    scene_.colorSpace = name;
}

void SceneBuilder::camera(const std::string& type, ParamSet params, const SourceLocation& loc) {
    setPlugin(scene_.camera, "Camera", type, std::move(params), loc);
    std::array<TransformPair, 2> cameraToWorld = {ctm_[0].inverted(), ctm_[1].inverted()};
    if (!isFinite(cameraToWorld[0].m) || !isFinite(cameraToWorld[1].m))
        throwSceneError(loc, "Camera: the current transform is singular (cannot be inverted)");
    scene_.camera.cameraToWorld = cameraToWorld[0].m;
    scene_.camera.cameraToWorldEnd = cameraToWorld[1].m;
    namedCoordinateSystems_["camera"] = cameraToWorld;
}

void SceneBuilder::film(const std::string& type, ParamSet params, const SourceLocation& loc) {
    setPlugin(scene_.film, "Film", type, std::move(params), loc);
}

void SceneBuilder::sampler(const std::string& type, ParamSet params, const SourceLocation& loc) {
    setPlugin(scene_.sampler, "Sampler", type, std::move(params), loc);
}

void SceneBuilder::pixelFilter(const std::string& type, ParamSet params,
                               const SourceLocation& loc) {
    setPlugin(scene_.pixelFilter, "PixelFilter", type, std::move(params), loc);
}

void SceneBuilder::accelerator(const std::string& type, ParamSet params,
                               const SourceLocation& loc) {
    setPlugin(scene_.accelerator, "Accelerator", type, std::move(params), loc);
}

void SceneBuilder::renderer(const std::string& type, ParamSet params, const SourceLocation& loc) {
    setPlugin(scene_.renderer, "Renderer", type, std::move(params), loc);
}

void SceneBuilder::surfaceIntegrator(const std::string& directive, const std::string& type,
                                     ParamSet params, const SourceLocation& loc) {
    setPlugin(scene_.surfaceIntegrator,
              directive == "Integrator" ? "Integrator" : "SurfaceIntegrator", type,
              std::move(params), loc);
}

void SceneBuilder::volumeIntegrator(const std::string& type, ParamSet params,
                                    const SourceLocation& loc) {
    setPlugin(scene_.volumeIntegrator, "VolumeIntegrator", type, std::move(params), loc);
}

// --- transforms ------------------------------------------------------------------------------

void SceneBuilder::identity(const SourceLocation& loc) {
    updateTransforms(loc, "Identity", [](const TransformPair&) { return TransformPair{}; });
}

void SceneBuilder::translate(const Vec3& delta, const SourceLocation& loc) {
    TransformPair t{translateMatrix(delta), translateMatrix(-delta)};
    updateTransforms(loc, "Translate", [&](const TransformPair& c) { return c * t; });
}

void SceneBuilder::scale(const Vec3& s, const SourceLocation& loc) {
    TransformPair t{scaleMatrix(s), scaleMatrix(1.0 / s)};
    updateTransforms(loc, "Scale", [&](const TransformPair& c) { return c * t; });
}

void SceneBuilder::rotate(double degrees, const Vec3& axis, const SourceLocation& loc) {
    if (std::isfinite(degrees) && allFinite(axis) && !(glm::length(axis) > 0))
        throwSceneError(loc, "Rotate: the rotation axis has zero length");
    Mat4 m = rotateMatrix(degrees, axis);
    TransformPair t{m, glm::transpose(m)};
    updateTransforms(loc, "Rotate", [&](const TransformPair& c) { return c * t; });
}

void SceneBuilder::lookAt(const Vec3& eye, const Vec3& look, const Vec3& up,
                          const SourceLocation& loc) {
    if (!allFinite(eye) || !allFinite(look) || !allFinite(up))
        throwSceneError(loc, "LookAt: non-finite transform");
    if (eye == look) throwSceneError(loc, "LookAt: the eye and the look-at point are the same");
    TransformPair t;
    if (!lookAtMatrix(eye, look, up, &t.m, &t.inverse))
        throwSceneError(loc, "LookAt: up vector is parallel to the viewing direction");
    updateTransforms(loc, "LookAt", [&](const TransformPair& c) { return c * t; });
}

void SceneBuilder::concatTransform(const double m[16], const SourceLocation& loc) {
    Mat4 matrix = matrixFromPbrt(m);
    TransformPair t{matrix, glm::inverse(matrix)};
    updateTransforms(loc, "ConcatTransform", [&](const TransformPair& c) { return c * t; });
}

void SceneBuilder::transform(const double m[16], const SourceLocation& loc) {
    Mat4 matrix = matrixFromPbrt(m);
    TransformPair t{matrix, glm::inverse(matrix)};
    updateTransforms(loc, "Transform", [&](const TransformPair&) { return t; });
}

void SceneBuilder::coordinateSystem(const StringArg& name, const SourceLocation&) {
    namedCoordinateSystems_[name.text] = ctm_;
}

void SceneBuilder::coordSysTransform(const StringArg& name, const SourceLocation&) {
    auto it = namedCoordinateSystems_.find(name.text);
    if (it == namedCoordinateSystems_.end()) {
        diag_.warning(name.location, "CoordSysTransform: unknown coordinate system '" + name.text +
                                         "'; transform unchanged");
        return;
    }
    ctm_ = it->second;
}

void SceneBuilder::activeTransform(ActiveTransformMode mode, const SourceLocation&) {
    switch (mode) {
        case ActiveTransformMode::StartTime:
            activeMask_ = 1;
            break;
        case ActiveTransformMode::EndTime:
            activeMask_ = 2;
            break;
        case ActiveTransformMode::All:
            activeMask_ = 3;
            break;
    }
}

void SceneBuilder::transformTimes(double start, double end, const SourceLocation& loc) {
    requireOptionsBlock("TransformTimes", loc);
    scene_.transformStartTime = start;
    scene_.transformEndTime = end;
}

void SceneBuilder::reverseOrientation(const SourceLocation&) {
    attributes_.reverseOrientation = !attributes_.reverseOrientation;
}

// --- blocks ----------------------------------------------------------------------------------

void SceneBuilder::worldBegin(const SourceLocation& loc) {
    if (inWorld_) diag_.warning(loc, "WorldBegin again: the transform is reset to identity");
    inWorld_ = true;
    ctm_ = {TransformPair{}, TransformPair{}};
    activeMask_ = 3;
    namedCoordinateSystems_["world"] = ctm_;
    scene_.worldBegin = loc;
}

void SceneBuilder::worldEnd(const SourceLocation& loc) {
    if (!inWorld_) diag_.warning(loc, "WorldEnd without WorldBegin");
    warnOpenBlocks();
}

void SceneBuilder::attributeBegin(const SourceLocation& loc) {
    pushBlock(BlockKind::Attribute, loc);
}

void SceneBuilder::attributeEnd(const SourceLocation& loc) {
    popBlock(BlockKind::Attribute, "AttributeEnd", loc);
}

void SceneBuilder::transformBegin(const SourceLocation& loc) {
    pushBlock(BlockKind::Transform, loc);
}

void SceneBuilder::transformEnd(const SourceLocation& loc) {
    popBlock(BlockKind::Transform, "TransformEnd", loc);
}

void SceneBuilder::objectBegin(const StringArg& name, const SourceLocation& loc) {
    requireWorldBlock("ObjectBegin", loc);
    if (inObject_)
        throwSceneError(loc, "ObjectBegin \"" + name.text + "\" inside the definition of \"" +
                                 currentObject_ + "\" (ObjectBegin cannot be nested)");
    if (scene_.objects.count(name.text))
        throwSceneError(name.location,
                        "ObjectBegin: object \"" + name.text + "\" is already defined");
    pushBlock(BlockKind::Object, loc);
    inObject_ = true;
    currentObject_ = name.text;
    scene_.objects[name.text];  // an empty object is still an object
}

void SceneBuilder::objectEnd(const SourceLocation& loc) {
    popBlock(BlockKind::Object, "ObjectEnd", loc);
    inObject_ = false;
    currentObject_.clear();
}

void SceneBuilder::objectInstance(const StringArg& name, const SourceLocation& loc) {
    requireWorldBlock("ObjectInstance", loc);
    if (inObject_)
        throwSceneError(
            loc, "ObjectInstance inside the definition of object \"" + currentObject_ + "\"");
    if (!scene_.objects.count(name.text))
        throwSceneError(name.location, "ObjectInstance: unknown object \"" + name.text + "\"");
    InstanceDesc inst;
    inst.objectName = name.text;
    inst.instanceToWorld = ctm_[0].m;
    inst.location = loc;
    scene_.instances.push_back(std::move(inst));
}

// --- world -----------------------------------------------------------------------------------

void SceneBuilder::attribute(const StringArg& target, ParamSet params, const SourceLocation& loc) {
    requireWorldBlock("Attribute", loc);
    ParamSet* defaults = nullptr;
    if (target.text == "shape")
        defaults = &attributes_.shapeDefaults;
    else if (target.text == "light")
        defaults = &attributes_.lightDefaults;
    else if (target.text == "material")
        defaults = &attributes_.materialDefaults;
    else if (target.text == "medium")
        defaults = &attributes_.mediumDefaults;
    else if (target.text == "texture")
        defaults = &attributes_.textureDefaults;
    else
        throwSceneError(target.location, "Attribute: unknown target \"" + target.text +
                                             "\" (expected shape, light, material, medium or "
                                             "texture)");
    for (const Param& p : params.params()) defaults->add(p);
    if (approximateBytes(*defaults) > kMaxDefaultsBytes)
        throwSceneError(target.location,
                        "Attribute \"" + target.text + "\": the defaults hold more than " +
                            std::to_string(kMaxDefaultsBytes >> 10) + " KiB of values (every " +
                            target.text +
                            " gets a copy); give large values to the directives themselves");
}

void SceneBuilder::shape(const std::string& type, ParamSet params, const SourceLocation& loc,
                         const std::string& baseDirectory) {
    requireWorldBlock("Shape", loc);
    ShapeDesc s;
    s.type = type;
    s.params = std::move(params);
    s.params.addDefaults(attributes_.shapeDefaults);
    s.objectToWorld = ctm_[0].m;
    s.objectToWorldEnd = ctm_[1].m;
    s.reverseOrientation = attributes_.reverseOrientation;
    s.material = attributes_.material;
    s.areaLight = attributes_.areaLight;
    s.insideMedium = attributes_.insideMedium;
    s.outsideMedium = attributes_.outsideMedium;
    s.location = loc;
    s.baseDirectory = baseDirectory;
    if (inObject_)
        scene_.objects[currentObject_].push_back(std::move(s));
    else
        scene_.shapes.push_back(std::move(s));
}

int SceneBuilder::addMaterial(MaterialDesc m, ParamSet params, const SourceLocation& loc,
                              const std::string& baseDirectory) {
    m.params = std::move(params);
    m.params.addDefaults(attributes_.materialDefaults);
    m.location = loc;
    m.baseDirectory = baseDirectory;
    scene_.materials.push_back(std::move(m));
    return static_cast<int>(scene_.materials.size()) - 1;
}

void SceneBuilder::material(const std::string& type, ParamSet params, const SourceLocation& loc,
                            const std::string& baseDirectory) {
    requireWorldBlock("Material", loc);
    MaterialDesc m;
    m.type = type;
    attributes_.material = addMaterial(std::move(m), std::move(params), loc, baseDirectory);
}

void SceneBuilder::makeNamedMaterial(const StringArg& name, ParamSet params,
                                     const SourceLocation& loc, const std::string& baseDirectory) {
    requireWorldBlock("MakeNamedMaterial", loc);
    MaterialDesc m;
    m.type = takeType("MakeNamedMaterial", name.text, &params, loc);
    m.name = name.text;
    if (scene_.namedMaterials.count(name.text))
        diag_.warning(name.location,
                      "MakeNamedMaterial: material \"" + name.text + "\" redefined; later wins");
    scene_.namedMaterials[name.text] =
        addMaterial(std::move(m), std::move(params), loc, baseDirectory);
}

void SceneBuilder::namedMaterial(const StringArg& name, const SourceLocation& loc) {
    requireWorldBlock("NamedMaterial", loc);
    auto it = scene_.namedMaterials.find(name.text);
    if (it == scene_.namedMaterials.end())
        throwSceneError(name.location, "NamedMaterial: unknown material \"" + name.text + "\"");
    attributes_.material = it->second;
}

void SceneBuilder::texture(const std::string& name, const std::string& valueType,
                           const std::string& className, ParamSet params, const SourceLocation& loc,
                           const std::string& baseDirectory) {
    requireWorldBlock("Texture", loc);
    if (valueType != "float" && valueType != "spectrum" && valueType != "color" &&
        valueType != "rgb")
        diag_.warning(loc, "Texture \"" + name + "\": value type \"" + valueType +
                               "\" is not \"float\" or \"spectrum\"/\"color\"");
    TextureDesc t;
    t.name = name;
    t.valueType = valueType;
    t.className = className;
    t.params = std::move(params);
    t.params.addDefaults(attributes_.textureDefaults);
    t.objectToWorld = ctm_[0].m;
    t.location = loc;
    t.baseDirectory = baseDirectory;
    scene_.textures.push_back(std::move(t));
}

void SceneBuilder::lightSource(const std::string& type, ParamSet params, const SourceLocation& loc,
                               const std::string& baseDirectory) {
    requireWorldBlock("LightSource", loc);
    LightDesc l;
    l.type = type;
    l.params = std::move(params);
    l.params.addDefaults(attributes_.lightDefaults);
    l.lightToWorld = ctm_[0].m;
    l.location = loc;
    l.baseDirectory = baseDirectory;
    scene_.lights.push_back(std::move(l));
}

void SceneBuilder::areaLightSource(const std::string& type, ParamSet params,
                                   const SourceLocation& loc, const std::string& baseDirectory) {
    requireWorldBlock("AreaLightSource", loc);
    LightDesc l;
    l.type = type;
    l.params = std::move(params);
    l.params.addDefaults(attributes_.lightDefaults);
    l.lightToWorld = ctm_[0].m;
    l.location = loc;
    l.baseDirectory = baseDirectory;
    scene_.areaLights.push_back(std::move(l));
    attributes_.areaLight = static_cast<int>(scene_.areaLights.size()) - 1;
}

void SceneBuilder::volume(const std::string& type, ParamSet params, const SourceLocation& loc) {
    requireWorldBlock("Volume", loc);
    MediumDesc m;
    m.type = type;
    m.params = std::move(params);
    m.params.addDefaults(attributes_.mediumDefaults);
    m.mediumToWorld = ctm_[0].m;
    m.location = loc;
    scene_.media.push_back(std::move(m));
}

void SceneBuilder::makeNamedMedium(const StringArg& name, ParamSet params,
                                   const SourceLocation& loc) {
    MediumDesc m;
    m.name = name.text;
    m.type = takeType("MakeNamedMedium", name.text, &params, loc);
    m.params = std::move(params);
    m.params.addDefaults(attributes_.mediumDefaults);
    m.mediumToWorld = ctm_[0].m;
    m.location = loc;
    for (const MediumDesc& other : scene_.media)
        if (!other.name.empty() && other.name == name.text)
            diag_.warning(name.location,
                          "MakeNamedMedium: medium \"" + name.text + "\" redefined; later wins");
    scene_.media.push_back(std::move(m));
}

void SceneBuilder::mediumInterface(const std::string& inside, const std::string& outside,
                                   const SourceLocation&) {
    attributes_.insideMedium = inside;
    attributes_.outsideMedium = outside;
}

void SceneBuilder::endOfInput(const SourceLocation&) {
    warnOpenBlocks();
}

}  // namespace pbrt
