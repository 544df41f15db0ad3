// A small JSON document model for editing files in place (glTF): numbers and strings keep their
// source text, objects their key order, so that what is not edited is written back as it was
// read (up to white space).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pbrt::bake {

class JsonError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct Json {
    enum class Type { Null, Bool, Number, String, Array, Object };
    Type type = Type::Null;
    std::string text;  // Number: its source text; String: its decoded value; Bool: true/false
    std::vector<Json> items;                           // Array
    std::vector<std::pair<std::string, Json>> fields;  // Object, in source order

    static Json number(double v);
    static Json number(int64_t v);
    static Json string(const std::string& s);
    static Json array();
    static Json object();

    bool isObject() const { return type == Type::Object; }
    bool isArray() const { return type == Type::Array; }
    bool isNumber() const { return type == Type::Number; }
    bool isString() const { return type == Type::String; }
    // The field, or null if absent (or this is not an object).
    const Json* find(const std::string& key) const;
    Json* find(const std::string& key);
    // The field, added (null) at the end if absent; this must be an object.
    Json& operator[](const std::string& key);
    double asDouble() const;    // throws JsonError unless a number
    int64_t asInteger() const;  // throws JsonError unless a whole number
};

// Throws JsonError with the byte offset of the problem.
Json parseJson(const std::string& text);
// Compact, with the source text of numbers; strings escaped as JSON requires.
std::string writeJson(const Json& value);

}  // namespace pbrt::bake
