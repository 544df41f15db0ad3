// Shape dispatch and the scene's geometry (world shapes, then flattened object instances).
#include "core/scene/shapes.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "core/runtime/suggest.h"
#include "core/scene/shapes/shape_builders.h"

namespace pbrt {

namespace {

using Builder = void (*)(const shapes::BuildContext&, Geometry&);

struct BuilderEntry {
    const char* type;
    Builder build;
};

constexpr BuilderEntry kBuilders[] = {
    {"trianglemesh", shapes::buildTriangleMesh},
    {"plymesh", shapes::buildPlyMesh},
    {"meshfile", shapes::buildMeshFile},
    {"sphere", shapes::buildSphere},
    {"disk", shapes::buildDisk},
    {"loopsubdiv", shapes::buildLoopSubdiv},
    {"bilinearmesh", shapes::buildBilinearMesh},
};

// pbrt-v2/v3/v4 shapes this renderer knows but does not build.
constexpr const char* kUnsupported[] = {"cylinder", "cone",  "paraboloid", "hyperboloid",
                                        "curve",    "nurbs", "heightfield"};

}  // namespace

std::vector<std::string> renderedShapeTypes() {
    std::vector<std::string> names;
    for (const BuilderEntry& entry : kBuilders) names.push_back(entry.type);
    return names;
}

std::vector<std::string> unrenderedShapeTypes() {
    return std::vector<std::string>(std::begin(kUnsupported), std::end(kUnsupported));
}

namespace {

// A type that is neither built nor one of pbrt's is an error: a misspelt occluder must not
// vanish from a visibility computation.
void requireKnownShapeType(const ShapeDesc& shape) {
    std::vector<std::string> names = renderedShapeTypes();
    for (const std::string& type : unrenderedShapeTypes()) names.push_back(type);
    if (std::find(names.begin(), names.end(), shape.type) != names.end()) return;
    std::string message = "unknown shape '" + shape.type + "'";
    std::vector<std::string> close = closestNames(shape.type, names);
    if (!close.empty())
        message += "; did you mean " + quotedList(close) + "?";
    else
        message += "; known: " + quotedList(names, " and ");
    throwSceneError(shape.location, message);
}

// Appends a prototype (an object built in its own space) transformed by instanceToWorld.
void appendInstance(const Geometry& prototype, const Mat4& instanceToWorld, int instanceIndex,
                    const SourceLocation& where, Geometry& out) {
    if (!isFinite(instanceToWorld))
        throwSceneError(where, "the transform of this object instance is not finite");
    const double det = glm::determinant(glm::dmat3(instanceToWorld));
    const bool needNormals = !prototype.quadrics.empty() || [&] {
        for (const TriangleMesh& m : prototype.meshes)
            if (!m.normals.empty()) return true;
        return false;
    }();
    if (needNormals && (!(std::abs(det) > 0) || !std::isfinite(det)))
        throwSceneError(where, "the transform of this object instance is singular");
    const glm::dmat3 normalMatrix =
        needNormals ? glm::transpose(glm::inverse(glm::dmat3(instanceToWorld))) : glm::dmat3(1.0);
    const bool swaps = det < 0;

    const int meshBase = static_cast<int>(out.meshes.size());
    const int quadricBase = static_cast<int>(out.quadrics.size());
    for (const TriangleMesh& source : prototype.meshes) {
        TriangleMesh mesh;
        mesh.origin = source.origin;
        mesh.origin.instanceIndex = instanceIndex;
        mesh.positions.resize(source.positions.size());
        for (size_t i = 0; i < source.positions.size(); ++i) {
            glm::vec3 p(transformPoint(instanceToWorld, glm::dvec3(source.positions[i])));
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
                throwSceneError(where, "vertex " + std::to_string(i) + " of a '" +
                                           source.origin.type +
                                           "' shape of this instance is outside the float "
                                           "range once transformed to world space");
            mesh.positions[i] = p;
        }
        mesh.normals.resize(source.normals.size());
        for (size_t i = 0; i < source.normals.size(); ++i)
            mesh.normals[i] =
                glm::vec3(glm::normalize(normalMatrix * glm::dvec3(source.normals[i])));
        mesh.uvs = source.uvs;
        mesh.indices = source.indices;
        // A tessellation's winding follows its normals (see quadrics.cpp).
        if (source.analytic >= 0 && swaps)
            for (size_t i = 0; i < mesh.indices.size(); i += 3)
                std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
        mesh.sourceVertexCount = source.sourceVertexCount;
        mesh.analytic = source.analytic >= 0 ? quadricBase + source.analytic : -1;
        out.meshes.push_back(std::move(mesh));
    }
    for (const Quadric& source : prototype.quadrics) {
        Quadric q = source;
        q.origin.instanceIndex = instanceIndex;
        q.objectToWorld = instanceToWorld * source.objectToWorld;
        q.worldToObject = glm::inverse(q.objectToWorld);
        q.mesh = source.mesh >= 0 ? meshBase + source.mesh : -1;
        out.quadrics.push_back(q);
    }
}

}  // namespace

void appendShape(const ShapeDesc& shape, const Mat4& toWorld, const ShapeOrigin& origin,
                 Geometry& out, Diagnostics& diag, std::vector<std::string>* filesRead,
                 const GeometryBuildOptions& options) {
    const shapes::BuildContext ctx{shape, toWorld, origin, diag, filesRead, options};
    for (const BuilderEntry& entry : kBuilders) {
        if (shape.type == entry.type) {
            if (!isFinite(toWorld))
                throwSceneError(shape.location,
                                "the transform of shape '" + shape.type + "' is not finite");
            entry.build(ctx, out);
            return;
        }
    }
    requireKnownShapeType(shape);
    // Not built: its parameters are covered by this one warning, not by unused-parameter ones.
    shape.params.markAllUsed();
    diag.warningOnce("shape:" + shape.type, shape.location,
                     "shape '" + shape.type +
                         "' is not supported by this build; it is kept as a description and not "
                         "rendered");
}

Geometry buildGeometry(const SceneDescription& scene, Diagnostics& diag,
                       std::vector<std::string>* filesRead, const GeometryBuildOptions& options) {
    Geometry geometry;
    for (size_t i = 0; i < scene.shapes.size(); ++i) {
        const ShapeDesc& shape = scene.shapes[i];
        ShapeOrigin origin;
        origin.shapeIndex = static_cast<int>(i);
        origin.type = shape.type;
        origin.location = shape.location;
        appendShape(shape, shape.objectToWorld, origin, geometry, diag, filesRead, options);
    }

    // An object never instanced is not built, but a misspelt type in it is still an error.
    for (const auto& object : scene.objects)
        for (const ShapeDesc& shape : object.second) requireKnownShapeType(shape);

    // Each object is built once, in its own space (its shapes' objectToWorld), the first time
    // an instance names it, then transformed per instance: instanceToWorld * objectToWorld.
    std::map<std::string, Geometry> prototypes;
    for (size_t j = 0; j < scene.instances.size(); ++j) {
        const InstanceDesc& instance = scene.instances[j];
        auto found = prototypes.find(instance.objectName);
        if (found == prototypes.end()) {
            auto object = scene.objects.find(instance.objectName);
            if (object == scene.objects.end())
                throwSceneError(instance.location,
                                "object '" + instance.objectName + "' is not defined");
            Geometry prototype;
            for (size_t k = 0; k < object->second.size(); ++k) {
                const ShapeDesc& shape = object->second[k];
                ShapeOrigin origin;
                origin.objectShapeIndex = static_cast<int>(k);
                origin.type = shape.type;
                origin.location = shape.location;
                appendShape(shape, shape.objectToWorld, origin, prototype, diag, filesRead,
                            options);
            }
            found = prototypes.emplace(instance.objectName, std::move(prototype)).first;
        }
        appendInstance(found->second, instance.instanceToWorld, static_cast<int>(j),
                       instance.location, geometry);
    }
    return geometry;
}

}  // namespace pbrt
