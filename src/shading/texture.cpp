#include "shading/texture.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/image/image_io.h"
#include "core/plugin/loader.h"
#include "core/runtime/stats.h"

namespace pbrt {

namespace {

PluginInfo textureInfo(std::string name, std::string summary, std::vector<ParamSpec> params) {
    PluginInfo info{
        PluginCategory::Integrator, std::move(name), std::move(summary), std::move(params), {}, {}};
    info.noun = "texture";
    return info;
}

const std::vector<ParamSpec> kMappingParams = {
    {"string", "mapping", "uv", "texture coordinates: 'uv' (others are read as 'uv', warning)"},
    {"float", "uscale", "1", "s = uscale * u + udelta"},
    {"float", "vscale", "1", "t = vscale * v + vdelta"},
    {"float", "udelta", "0", "offset of s"},
    {"float", "vdelta", "0", "offset of t"},
};

std::vector<ParamSpec> withMapping(std::vector<ParamSpec> own) {
    own.insert(own.end(), kMappingParams.begin(), kMappingParams.end());
    return own;
}

const PluginInfo& constantInfo() {
    static const PluginInfo kInfo =
        textureInfo("constant", "One value everywhere.",
                    {{"spectrum texture", "value", "1", "the value (float textures: one number)"}});
    return kInfo;
}

const PluginInfo& scaleInfo() {
    static const PluginInfo kInfo =
        textureInfo("scale", "The product of two textures or values.",
                    {{"spectrum texture", "tex1", "1", "first factor (pbrt-v2/v3)"},
                     {"spectrum texture", "tex2", "1", "second factor (pbrt-v2/v3)"},
                     {"spectrum texture", "tex", "", "pbrt-v4: the texture scaled"},
                     {"float texture", "scale", "", "pbrt-v4: the scale"}});
    return kInfo;
}

const PluginInfo& checkerboardInfo() {
    static const PluginInfo kInfo = textureInfo(
        "checkerboard",
        "tex1 where floor(s) + floor(t) is even, tex2 where it is odd (2D, point-sampled).",
        withMapping({{"spectrum texture", "tex1", "1", "even squares"},
                     {"spectrum texture", "tex2", "0", "odd squares"},
                     {"integer", "dimension", "2", "2 (3D checkerboards are read as 2D, warning)"},
                     {"string", "aamode", "", "pbrt-v2 antialiasing mode; ignored"}}));
    return kInfo;
}

const PluginInfo& imagemapInfo() {
    static const PluginInfo kInfo = textureInfo(
        "imagemap",
        "An OpenEXR image, bilinearly interpolated ((s,t) = (0,0) is the lower-left corner; "
        "in pbrt-v2 scenes, as pbrt-v2, the upper-left).",
        withMapping({{"string", "filename", "", "the image (OpenEXR)", true},
                     {"string", "wrap", "repeat", "outside [0,1]: 'repeat', 'black' or 'clamp'"},
                     {"float", "scale", "1", "multiplies the texels"},
                     {"bool", "invert", "false", "pbrt-v4: 1 - value"},
                     {"float", "maxanisotropy", "", "pbrt-v2/v3 filtering; ignored (bilinear)"},
                     {"bool", "trilinear", "", "pbrt-v2/v3 filtering; ignored (bilinear)"},
                     {"string", "filter", "", "pbrt-v4 filtering; ignored (bilinear)"},
                     {"float", "gamma", "", "pbrt-v2; ignored (OpenEXR is linear)"},
                     {"string", "encoding", "", "pbrt-v4; ignored (OpenEXR is linear)"}}));
    return kInfo;
}

const PluginInfo* tableFor(const std::string& className) {
    for (const PluginInfo* info : textureTables())
        if (info->name == className) return info;
    return nullptr;
}

template <typename T>
T fromRGB(const RGB& c);
template <>
float fromRGB<float>(const RGB& c) {
    return (c.r + c.g + c.b) / 3.0f;
}
template <>
RGB fromRGB<RGB>(const RGB& c) {
    return c;
}

template <typename T>
class ScaleTexture final : public Texture<T> {
  public:
    ScaleTexture(std::shared_ptr<const Texture<T>> a, std::shared_ptr<const FloatTexture> b)
        : a_(std::move(a)), b_(std::move(b)) {}
    T evaluate(const TextureContext& c) const override { return a_->evaluate(c) * b_->evaluate(c); }

  private:
    std::shared_ptr<const Texture<T>> a_;
    std::shared_ptr<const FloatTexture> b_;
};

template <typename T>
class ProductTexture final : public Texture<T> {
  public:
    ProductTexture(std::shared_ptr<const Texture<T>> a, std::shared_ptr<const Texture<T>> b)
        : a_(std::move(a)), b_(std::move(b)) {}
    T evaluate(const TextureContext& c) const override { return a_->evaluate(c) * b_->evaluate(c); }

  private:
    std::shared_ptr<const Texture<T>> a_, b_;
};

template <typename T>
class CheckerboardTexture final : public Texture<T> {
  public:
    CheckerboardTexture(UVMapping mapping, std::shared_ptr<const Texture<T>> even,
                        std::shared_ptr<const Texture<T>> odd)
        : mapping_(mapping), even_(std::move(even)), odd_(std::move(odd)) {}
    T evaluate(const TextureContext& c) const override {
        const glm::vec2 st = mapping_.map(c.uv);
        const long parity =
            static_cast<long>(std::floor(st.x)) + static_cast<long>(std::floor(st.y));
        return (parity & 1) == 0 ? even_->evaluate(c) : odd_->evaluate(c);
    }

  private:
    UVMapping mapping_;
    std::shared_ptr<const Texture<T>> even_, odd_;
};

template <typename T>
class ImageTexture final : public Texture<T> {
  public:
    ImageTexture(UVMapping mapping, std::shared_ptr<const ImageMap> image, float scale, bool invert)
        : mapping_(mapping), image_(std::move(image)), scale_(scale), invert_(invert) {}
    T evaluate(const TextureContext& c) const override {
        RGB v = image_->lookup(mapping_.map(c.uv)) * scale_;
        if (invert_) v = glm::max(RGB(0.0f), RGB(1.0f) - v);
        return fromRGB<T>(v);
    }

  private:
    UVMapping mapping_;
    std::shared_ptr<const ImageMap> image_;
    float scale_;
    bool invert_;
};

UVMapping mappingOf(const PluginParams& p, const std::string& textureName, Diagnostics& diag) {
    const std::string mapping = p.getString("mapping");
    if (mapping != "uv")
        diag.warningOnce("texture-mapping:" + mapping, p.locationOf("mapping"),
                         "texture '" + textureName + "': mapping '" + mapping +
                             "' is not simulated; 'uv' is used");
    UVMapping m;
    m.su = static_cast<float>(p.getFloat("uscale"));
    m.sv = static_cast<float>(p.getFloat("vscale"));
    m.du = static_cast<float>(p.getFloat("udelta"));
    m.dv = static_cast<float>(p.getFloat("vdelta"));
    return m;
}

}  // namespace

const std::vector<const PluginInfo*>& textureTables() {
    static const std::vector<const PluginInfo*> kTables = {&constantInfo(), &scaleInfo(),
                                                           &checkerboardInfo(), &imagemapInfo()};
    return kTables;
}

RGB ImageMap::lookup(const glm::vec2& st) const {
    // Texel centres at (i + 0.5) / width; t = 1 is the first (top) row.
    const float x = st.x * static_cast<float>(width) - 0.5f;
    const float y = (topRowAtT0 ? st.y : 1.0f - st.y) * static_cast<float>(height) - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
    const float ax = x - fx, ay = y - fy;
    auto texel = [&](int i, int j) -> RGB {
        switch (wrap) {
            case Wrap::Repeat:
                i = ((i % width) + width) % width;
                j = ((j % height) + height) % height;
                break;
            case Wrap::Clamp:
                i = std::clamp(i, 0, width - 1);
                j = std::clamp(j, 0, height - 1);
                break;
            case Wrap::Black:
                if (i < 0 || i >= width || j < 0 || j >= height) return RGB(0.0f);
                break;
        }
        return texels[static_cast<size_t>(j) * width + i];
    };
    return (1 - ax) * (1 - ay) * texel(x0, y0) + ax * (1 - ay) * texel(x0 + 1, y0) +
           (1 - ax) * ay * texel(x0, y0 + 1) + ax * ay * texel(x0 + 1, y0 + 1);
}

TextureLibrary::TextureLibrary(const SceneDescription& scene, Diagnostics& diag) {
    const bool topRowAtT0 = guessPbrtVersion(scene) == 2;
    std::map<std::string, std::shared_ptr<const ImageMap>> images;  // shared by path
    for (const TextureDesc& t : scene.textures) {
        const bool isFloat = t.valueType == "float";
        if (!isFloat && t.valueType != "spectrum" && t.valueType != "color" && t.valueType != "rgb")
            throwSceneError(t.location, "texture '" + t.name + "': type '" + t.valueType +
                                            "' must be 'float' or 'spectrum' (or 'color')");
        const PluginInfo* info = tableFor(t.className);
        if (!info) {
            diag.warningOnce("texture-class:" + t.className, t.location,
                             "texture class '" + t.className + "' is not simulated; texture '" +
                                 t.name + "' is the constant 1 (and so is every other '" +
                                 t.className + "' texture)");
            t.params.markAllUsed();
            if (isFloat)
                floats_[t.name] = std::make_shared<ConstantTexture<float>>(1.0f);
            else
                rgbs_[t.name] = std::make_shared<ConstantTexture<RGB>>(RGB(1.0f));
            continue;
        }
        checkParameters(t.params, *info, t.location, diag);
        PluginParams p(t.params, *info, t.location);
        for (const char* ignored :
             {"maxanisotropy", "trilinear", "filter", "gamma", "encoding", "aamode"})
            if (info->findParam(ignored)) t.params.markUsed(ignored);

        // A texture parameter of this texture, of the texture's own value type.
        auto floatArg = [&](const std::string& name, float fallback) {
            return floatParameter(t.params, name, fallback);
        };
        auto sameTypeFloat = [&](const std::string& name, float fallback) {
            return floatArg(name, fallback);
        };
        auto sameTypeRGB = [&](const std::string& name, float fallback) {
            return rgbParameter(t.params, name, RGB(fallback), t.baseDirectory);
        };

        auto build = [&](auto sameType, auto tag) {
            using T = decltype(tag);
            std::shared_ptr<const Texture<T>> out;
            if (t.className == "constant") {
                out = sameType("value", 1.0f);
            } else if (t.className == "scale") {
                if (p.has("tex") || p.has("scale")) {
                    out = std::make_shared<ScaleTexture<T>>(sameType("tex", 1.0f),
                                                            floatArg("scale", 1.0f));
                } else {
                    out = std::make_shared<ProductTexture<T>>(sameType("tex1", 1.0f),
                                                              sameType("tex2", 1.0f));
                }
            } else if (t.className == "checkerboard") {
                if (p.getInt("dimension") != 2)
                    diag.warningOnce("checkerboard3d", p.locationOf("dimension"),
                                     "texture '" + t.name +
                                         "': 3D checkerboards are not simulated; a 2D one in "
                                         "(s, t) is used");
                out = std::make_shared<CheckerboardTexture<T>>(
                    mappingOf(p, t.name, diag), sameType("tex1", 1.0f), sameType("tex2", 0.0f));
            } else {  // imagemap
                std::filesystem::path path(p.getString("filename"));
                if (path.is_relative() && !t.baseDirectory.empty())
                    path = std::filesystem::path(t.baseDirectory) / path;
                const std::string wrapName = p.getString("wrap");
                ImageMap::Wrap wrap = ImageMap::Wrap::Repeat;
                if (wrapName == "black")
                    wrap = ImageMap::Wrap::Black;
                else if (wrapName == "clamp")
                    wrap = ImageMap::Wrap::Clamp;
                else if (wrapName != "repeat")
                    p.fail("wrap", "texture '" + t.name +
                                       "': 'string wrap' must be 'repeat', "
                                       "'black' or 'clamp', not '" +
                                       wrapName + "'");
                std::string ext = path.extension().string();
                std::transform(ext.begin(), ext.end(), ext.begin(),
                               [](unsigned char c) { return std::tolower(c); });
                if (ext != ".exr") {
                    diag.warning(p.locationOf("filename"),
                                 "texture '" + t.name + "': only OpenEXR image maps are read; '" +
                                     path.string() + "' is replaced by the constant 1");
                    out = std::make_shared<ConstantTexture<T>>(T(1.0f));
                } else {
                    const std::string key = path.string() + "|" + wrapName;
                    // (topRowAtT0 is the same for the whole scene, so not part of the key.)
                    std::shared_ptr<const ImageMap>& image = images[key];
                    if (!image) {
                        RGBImage read;
                        try {
                            read = readEXR(path.string());
                        } catch (const std::exception& e) {
                            p.fail("filename", "texture '" + t.name + "': " + e.what());
                        }
                        Stats::instance().addFileRead(path.string());
                        auto map = std::make_shared<ImageMap>();
                        map->width = read.width;
                        map->height = read.height;
                        map->texels = std::move(read.pixels);
                        map->wrap = wrap;
                        map->topRowAtT0 = topRowAtT0;
                        for (RGB& c : map->texels)
                            if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b))
                                c = RGB(0.0f);
                        image = map;
                    }
                    out = std::make_shared<ImageTexture<T>>(mappingOf(p, t.name, diag), image,
                                                            static_cast<float>(p.getFloat("scale")),
                                                            p.getBool("invert"));
                }
            }
            return out;
        };
        if (isFloat)
            floats_[t.name] = build(sameTypeFloat, 0.0f);
        else
            rgbs_[t.name] = build(sameTypeRGB, RGB(0.0f));
    }
}

std::shared_ptr<const FloatTexture> TextureLibrary::floatParameter(const ParamSet& params,
                                                                   const std::string& name,
                                                                   float fallback) const {
    const Param* p = params.find(name);
    if (!p) return std::make_shared<ConstantTexture<float>>(fallback);
    p->used = true;
    if (p->type == ParamType::Texture) {
        const std::string& textureName = p->strings.empty() ? std::string() : p->strings[0];
        auto it = floats_.find(textureName);
        if (it == floats_.end())
            throwSceneError(p->location,
                            "'" + p->declaration() + "': no float texture named '" + textureName +
                                "'" +
                                (rgbs_.count(textureName) ? " (it is a spectrum texture)" : ""));
        return it->second;
    }
    const float v = static_cast<float>(params.getFloat(name, fallback));
    if (!std::isfinite(v)) throwSceneError(p->location, "'" + p->declaration() + "' is not finite");
    return std::make_shared<ConstantTexture<float>>(v);
}

std::shared_ptr<const RGBTexture> TextureLibrary::rgbParameter(
    const ParamSet& params, const std::string& name, const RGB& fallback,
    const std::string& baseDirectory) const {
    const Param* p = params.find(name);
    if (!p) return std::make_shared<ConstantTexture<RGB>>(fallback);
    p->used = true;
    if (p->type == ParamType::Texture) {
        const std::string& textureName = p->strings.empty() ? std::string() : p->strings[0];
        auto it = rgbs_.find(textureName);
        if (it == rgbs_.end())
            throwSceneError(p->location,
                            "'" + p->declaration() + "': no spectrum texture named '" +
                                textureName + "'" +
                                (floats_.count(textureName) ? " (it is a float texture)" : ""));
        return it->second;
    }
    if (p->type == ParamType::Float || p->type == ParamType::Integer) {
        const float v = static_cast<float>(params.getFloat(name, 1.0));
        return std::make_shared<ConstantTexture<RGB>>(RGB(v));
    }
    return std::make_shared<ConstantTexture<RGB>>(spectrumParameter(*p, baseDirectory));
}

}  // namespace pbrt
