// Typed parameter lists, as written in a scene file: "type name" value(s).
//
// A ParamSet remembers where each parameter was written and whether anything read it, so the
// loader can report unused parameters with their locations. Type names are canonicalized
// (point -> point3, vector -> vector3, normal -> normal3, color -> rgb) but the spelling the user
// wrote is kept for messages.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/runtime/error.h"

namespace pbrt {

enum class ParamType {
    Integer,
    Float,
    Bool,
    String,
    Texture,
    Point2,
    Point3,
    Vector2,
    Vector3,
    Normal3,
    RGB,
    XYZ,
    Blackbody,
    Spectrum,
};

// Parses a type name as written ("point", "normal3", "color", ...). nullopt if unknown.
std::optional<ParamType> parseParamType(std::string_view name);
// The canonical spelling ("point3", "rgb", ...).
const char* paramTypeName(ParamType type);
// Number of scalar components per element (3 for point3, 1 for float, 0 for strings/bools).
int paramTypeArity(ParamType type);
// True for types whose values are numbers.
bool paramTypeIsNumeric(ParamType type);

struct Param {
    ParamType type = ParamType::Float;
    std::string typeName;  // as written, e.g. "color"
    std::string name;
    std::vector<double> numbers;       // numeric types (and spectrum given as numbers)
    std::vector<std::string> strings;  // string, texture (and spectrum given as a file name)
    std::vector<bool> bools;           // bool
    SourceLocation location;           // where the "type name" string was written
    mutable bool used = false;

    size_t valueCount() const { return numbers.size() + strings.size() + bools.size(); }
    // "float fov" as written; used in messages.
    std::string declaration() const { return typeName + " " + name; }
};

class ParamSet {
  public:
    // Adds a parameter; one of the same name replaces the earlier one (later wins, as in pbrt).
    void add(Param param);
    // Adds every parameter of `defaults` whose name is not already present (for Attribute).
    void addDefaults(const ParamSet& defaults);

    const Param* find(std::string_view name) const;
    bool has(std::string_view name) const { return find(name) != nullptr; }
    bool empty() const { return params_.empty(); }
    size_t size() const { return params_.size(); }
    const std::vector<Param>& params() const { return params_; }

    // Typed single-value lookups: return the default if absent; throw SceneError at the
    // parameter's location if present with the wrong type or not exactly one value.
    // Each marks the parameter used.
    int getInt(std::string_view name, int fallback) const;
    double getFloat(std::string_view name, double fallback) const;  // accepts integer too
    bool getBool(std::string_view name, bool fallback) const;
    std::string getString(std::string_view name, const std::string& fallback) const;
    glm::dvec3 getPoint3(std::string_view name, const glm::dvec3& fallback) const;
    glm::dvec3 getRGB(std::string_view name, const glm::dvec3& fallback) const;

    // Array lookups: empty if absent. Type-checked, mark used.
    std::vector<int> getInts(std::string_view name) const;
    std::vector<double> getFloats(std::string_view name) const;  // integer accepted
    std::vector<std::string> getStrings(std::string_view name) const;
    std::vector<glm::dvec3> getPoint3s(std::string_view name) const;   // point3
    std::vector<glm::dvec3> getVector3s(std::string_view name) const;  // vector3
    std::vector<glm::dvec3> getNormal3s(std::string_view name) const;  // normal3
    std::vector<glm::dvec2> getPoint2s(std::string_view name) const;   // point2

    // Marks a parameter used without reading it (e.g. one a plugin deliberately ignores).
    void markUsed(std::string_view name) const;
    void markAllUsed() const;
    // Parameters nothing has read yet.
    std::vector<const Param*> unused() const;

  private:
    const Param& require(std::string_view name, std::initializer_list<ParamType> types) const;
    std::vector<Param> params_;
};

}  // namespace pbrt
