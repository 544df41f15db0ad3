#include "core/scene/params.h"

#include <cmath>

namespace pbrt {

namespace {
struct TypeEntry {
    const char* spelling;
    ParamType type;
};
constexpr TypeEntry kTypeNames[] = {
    {"integer", ParamType::Integer},
    {"float", ParamType::Float},
    {"bool", ParamType::Bool},
    {"string", ParamType::String},
    {"texture", ParamType::Texture},
    {"point2", ParamType::Point2},
    {"point", ParamType::Point3},
    {"point3", ParamType::Point3},
    {"vector2", ParamType::Vector2},
    {"vector", ParamType::Vector3},
    {"vector3", ParamType::Vector3},
    {"normal", ParamType::Normal3},
    {"normal3", ParamType::Normal3},
    {"color", ParamType::RGB},
    {"rgb", ParamType::RGB},
    {"xyz", ParamType::XYZ},
    {"blackbody", ParamType::Blackbody},
    {"spectrum", ParamType::Spectrum},
};
}  // namespace

std::optional<ParamType> parseParamType(std::string_view name) {
    for (const TypeEntry& e : kTypeNames)
        if (name == e.spelling) return e.type;
    return std::nullopt;
}

const char* paramTypeName(ParamType type) {
    switch (type) {
        case ParamType::Integer:
            return "integer";
        case ParamType::Float:
            return "float";
        case ParamType::Bool:
            return "bool";
        case ParamType::String:
            return "string";
        case ParamType::Texture:
            return "texture";
        case ParamType::Point2:
            return "point2";
        case ParamType::Point3:
            return "point3";
        case ParamType::Vector2:
            return "vector2";
        case ParamType::Vector3:
            return "vector3";
        case ParamType::Normal3:
            return "normal3";
        case ParamType::RGB:
            return "rgb";
        case ParamType::XYZ:
            return "xyz";
        case ParamType::Blackbody:
            return "blackbody";
        case ParamType::Spectrum:
            return "spectrum";
    }
    return "?";
}

int paramTypeArity(ParamType type) {
    switch (type) {
        case ParamType::Integer:
        case ParamType::Float:
        case ParamType::Blackbody:
        case ParamType::Spectrum:
            return 1;
        case ParamType::Point2:
        case ParamType::Vector2:
            return 2;
        case ParamType::Point3:
        case ParamType::Vector3:
        case ParamType::Normal3:
        case ParamType::RGB:
        case ParamType::XYZ:
            return 3;
        case ParamType::Bool:
        case ParamType::String:
        case ParamType::Texture:
            return 0;
    }
    return 0;
}

bool paramTypeIsNumeric(ParamType type) {
    return type != ParamType::Bool && type != ParamType::String && type != ParamType::Texture;
}

void ParamSet::add(Param param) {
    for (Param& p : params_) {
        if (p.name == param.name) {
            p = std::move(param);
            return;
        }
    }
    params_.push_back(std::move(param));
}

void ParamSet::addDefaults(const ParamSet& defaults) {
    for (const Param& p : defaults.params_)
        if (!has(p.name)) params_.push_back(p);
}

const Param* ParamSet::find(std::string_view name) const {
    for (const Param& p : params_)
        if (p.name == name) return &p;
    return nullptr;
}

const Param& ParamSet::require(std::string_view name,
                               std::initializer_list<ParamType> types) const {
    const Param* p = find(name);
    // Callers check presence first; this is only reached with a present parameter.
    bool ok = false;
    for (ParamType t : types) ok = ok || p->type == t;
    if (!ok) {
        std::string expected;
        for (ParamType t : types) {
            if (!expected.empty()) expected += " or ";
            expected += paramTypeName(t);
        }
        throwSceneError(p->location, "parameter '" + p->declaration() + "' has type '" +
                                         p->typeName + "', but '" + std::string(name) +
                                         "' must be " + expected);
    }
    p->used = true;
    return *p;
}

namespace {
void requireSingle(const Param& p, size_t count) {
    if (count != 1)
        throwSceneError(p.location, "parameter '" + p.declaration() +
                                        "' needs exactly one value, got " + std::to_string(count));
}
}  // namespace

int ParamSet::getInt(std::string_view name, int fallback) const {
    if (!has(name)) return fallback;
    const Param& p = require(name, {ParamType::Integer});
    requireSingle(p, p.numbers.size());
    return static_cast<int>(p.numbers[0]);
}

double ParamSet::getFloat(std::string_view name, double fallback) const {
    if (!has(name)) return fallback;
    const Param& p = require(name, {ParamType::Float, ParamType::Integer});
    requireSingle(p, p.numbers.size());
    return p.numbers[0];
}

bool ParamSet::getBool(std::string_view name, bool fallback) const {
    if (!has(name)) return fallback;
    const Param& p = require(name, {ParamType::Bool});
    requireSingle(p, p.bools.size());
    return p.bools[0];
}

std::string ParamSet::getString(std::string_view name, const std::string& fallback) const {
    if (!has(name)) return fallback;
    const Param& p = require(name, {ParamType::String, ParamType::Texture});
    requireSingle(p, p.strings.size());
    return p.strings[0];
}

glm::dvec3 ParamSet::getPoint3(std::string_view name, const glm::dvec3& fallback) const {
    if (!has(name)) return fallback;
    const Param& p = require(name, {ParamType::Point3});
    if (p.numbers.size() != 3)
        throwSceneError(p.location, "parameter '" + p.declaration() + "' needs exactly one point");
    return {p.numbers[0], p.numbers[1], p.numbers[2]};
}

glm::dvec3 ParamSet::getRGB(std::string_view name, const glm::dvec3& fallback) const {
    if (!has(name)) return fallback;
    const Param& p = require(name, {ParamType::RGB});
    if (p.numbers.size() != 3)
        throwSceneError(p.location, "parameter '" + p.declaration() + "' needs exactly 3 values");
    return {p.numbers[0], p.numbers[1], p.numbers[2]};
}

std::vector<int> ParamSet::getInts(std::string_view name) const {
    if (!has(name)) return {};
    const Param& p = require(name, {ParamType::Integer});
    std::vector<int> out;
    out.reserve(p.numbers.size());
    for (double v : p.numbers) out.push_back(static_cast<int>(v));
    return out;
}

std::vector<double> ParamSet::getFloats(std::string_view name) const {
    if (!has(name)) return {};
    return require(name, {ParamType::Float, ParamType::Integer}).numbers;
}

std::vector<std::string> ParamSet::getStrings(std::string_view name) const {
    if (!has(name)) return {};
    return require(name, {ParamType::String, ParamType::Texture}).strings;
}

namespace {
std::vector<glm::dvec3> toVec3s(const Param& p) {
    if (p.numbers.size() % 3 != 0)
        throwSceneError(p.location, "parameter '" + p.declaration() + "' has " +
                                        std::to_string(p.numbers.size()) +
                                        " values, not a multiple of 3");
    std::vector<glm::dvec3> out(p.numbers.size() / 3);
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = {p.numbers[3 * i], p.numbers[3 * i + 1], p.numbers[3 * i + 2]};
    return out;
}
}  // namespace

std::vector<glm::dvec3> ParamSet::getPoint3s(std::string_view name) const {
    if (!has(name)) return {};
    return toVec3s(require(name, {ParamType::Point3}));
}

std::vector<glm::dvec3> ParamSet::getVector3s(std::string_view name) const {
    if (!has(name)) return {};
    return toVec3s(require(name, {ParamType::Vector3}));
}

std::vector<glm::dvec3> ParamSet::getNormal3s(std::string_view name) const {
    if (!has(name)) return {};
    return toVec3s(require(name, {ParamType::Normal3}));
}

std::vector<glm::dvec2> ParamSet::getPoint2s(std::string_view name) const {
    if (!has(name)) return {};
    const Param& p = require(name, {ParamType::Point2, ParamType::Float});
    if (p.numbers.size() % 2 != 0)
        throwSceneError(p.location, "parameter '" + p.declaration() + "' has " +
                                        std::to_string(p.numbers.size()) +
                                        " values, not a multiple of 2");
    std::vector<glm::dvec2> out(p.numbers.size() / 2);
    for (size_t i = 0; i < out.size(); ++i) out[i] = {p.numbers[2 * i], p.numbers[2 * i + 1]};
    return out;
}

void ParamSet::markUsed(std::string_view name) const {
    if (const Param* p = find(name)) p->used = true;
}

void ParamSet::markAllUsed() const {
    for (const Param& p : params_) p.used = true;
}

std::vector<const Param*> ParamSet::unused() const {
    std::vector<const Param*> out;
    for (const Param& p : params_)
        if (!p.used) out.push_back(&p);
    return out;
}

}  // namespace pbrt
