// Textures: constant, scale, checkerboard and imagemap (OpenEXR), as float and RGB textures.
//
// Each texture class has a parameter table (a PluginInfo with noun "texture"): the single
// source of its checks, of `pbrt --describe texture:<name>` and of docs/plugins.md.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/plugin/plugin.h"
#include "core/scene/scene_description.h"
#include "shading/spectrum.h"

namespace pbrt {

// Where a texture is evaluated.
struct TextureContext {
    glm::vec2 uv{0.0f};
    glm::vec3 p{0.0f};  // world space
};

template <typename T>
class Texture {
  public:
    virtual ~Texture() = default;
    virtual T evaluate(const TextureContext& context) const = 0;
};
using FloatTexture = Texture<float>;
using RGBTexture = Texture<RGB>;

template <typename T>
class ConstantTexture final : public Texture<T> {
  public:
    explicit ConstantTexture(T value) : value_(value) {}
    T evaluate(const TextureContext&) const override { return value_; }
    T value() const { return value_; }

  private:
    T value_;
};

// The (u, v) -> (s, t) mapping of pbrt's "uv" mapping: s = su * u + du, t = sv * v + dv.
struct UVMapping {
    float su = 1, sv = 1, du = 0, dv = 0;
    glm::vec2 map(const glm::vec2& uv) const { return {su * uv.x + du, sv * uv.y + dv}; }
};

// An RGB image sampled bilinearly. pbrt-v3/v4: (s, t) = (0, 0) is the lower-left corner
// (t = 1 is the top row of the file); pbrt-v2 did not flip t, so in pbrt-v2 scenes t = 0 is the
// top row (topRowAtT0).
struct ImageMap {
    enum class Wrap { Repeat, Black, Clamp };
    int width = 0, height = 0;
    std::vector<RGB> texels;  // top row first
    Wrap wrap = Wrap::Repeat;
    bool topRowAtT0 = false;
    RGB lookup(const glm::vec2& st) const;
};

class TextureLibrary {
  public:
    // Builds every texture of the description, in file order (a texture may use earlier ones).
    // Image maps follow the orientation of the scene's pbrt version (guessPbrtVersion).
    TextureLibrary(const SceneDescription& scene, Diagnostics& diagnostics);

    // The texture or value a material parameter names: "texture Kd" "name", a value, or the
    // default. Marks the parameter used. Throws SceneError for an unknown texture name.
    std::shared_ptr<const FloatTexture> floatParameter(const ParamSet& params,
                                                       const std::string& name,
                                                       float fallback) const;
    std::shared_ptr<const RGBTexture> rgbParameter(const ParamSet& params, const std::string& name,
                                                   const RGB& fallback,
                                                   const std::string& baseDirectory) const;

  private:
    std::map<std::string, std::shared_ptr<const FloatTexture>> floats_;
    std::map<std::string, std::shared_ptr<const RGBTexture>> rgbs_;
};

// The parameter tables of the texture classes, for docs and --describe.
const std::vector<const PluginInfo*>& textureTables();

}  // namespace pbrt
