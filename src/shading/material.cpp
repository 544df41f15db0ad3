#include "shading/material.h"

#include <algorithm>
#include <cmath>

#include "core/plugin/loader.h"

namespace pbrt {

float roughnessToAlphaV2(float roughness) {
    const float r = std::max(roughness, 1e-4f);
    return std::sqrt(2.0f / (1.0f / r + 2.0f));
}

float roughnessToAlphaV3(float roughness) {
    const float x = std::log(std::max(roughness, 1e-3f));
    return 1.62142f + 0.819955f * x + 0.1734f * x * x + 0.0171201f * x * x * x +
           0.000640711f * x * x * x * x;
}

namespace {

PluginInfo materialInfo(std::string name, std::string summary, std::vector<ParamSpec> params) {
    params.push_back({"float texture", "bumpmap", "", "bump map; not simulated (warning)"});
    params.push_back(
        {"float texture", "displacement", "", "pbrt-v4 bump map; not simulated (warning)"});
    params.push_back({"string", "normalmap", "", "pbrt-v4 normal map; not simulated (warning)"});
    PluginInfo info{
        PluginCategory::Integrator, std::move(name), std::move(summary), std::move(params), {}, {}};
    info.noun = "material";
    return info;
}

const PluginInfo& matteInfo() {
    static const PluginInfo kInfo = materialInfo(
        "matte", "Diffuse reflection: Lambert, or Oren-Nayar when sigma > 0.",
        {{"spectrum texture", "Kd", "0.5", "diffuse reflectance"},
         {"float texture", "sigma", "0", "Oren-Nayar roughness: standard deviation in degrees"}});
    return kInfo;
}
const PluginInfo& diffuseInfo() {
    static const PluginInfo kInfo =
        materialInfo("diffuse", "pbrt-v4's Lambertian material (matte under its v4 name).",
                     {{"spectrum texture", "reflectance", "0.5", "diffuse reflectance"}});
    return kInfo;
}
const PluginInfo& plasticInfo() {
    static const PluginInfo kInfo = materialInfo(
        "plastic",
        "Lambert plus a Trowbridge-Reitz gloss with the Fresnel term of index 1.5 (pbrt-v2's "
        "plastic, with GGX in place of Blinn).",
        {{"spectrum texture", "Kd", "0.25", "diffuse reflectance"},
         {"spectrum texture", "Ks", "0.25", "glossy reflectance"},
         {"float texture", "roughness", "0.1", "gloss roughness"},
         {"bool", "remaproughness", "true",
          "map roughness to alpha: pbrt-v2 scenes sqrt(2 / (1/r + 2)), pbrt-v3 scenes v3's "
          "polynomial in ln r; false: alpha = roughness"}});
    return kInfo;
}
const PluginInfo& coatedDiffuseInfo() {
    static const PluginInfo kInfo = materialInfo(
        "coateddiffuse",
        "pbrt-v4's layered coated diffuse, approximated by plastic (Kd = reflectance, Ks = 1, "
        "warning).",
        {{"spectrum texture", "reflectance", "0.5", "diffuse reflectance under the coating"},
         {"float texture", "roughness", "0", "coating roughness"},
         {"float texture", "uroughness", "", "coating roughness in u (the mean is used)"},
         {"float texture", "vroughness", "", "coating roughness in v (the mean is used)"},
         {"bool", "remaproughness", "true",
          "alpha = sqrt(roughness) (pbrt-v4); false: alpha = "
          "roughness"},
         {"float texture", "thickness", "", "layer thickness; not simulated"},
         {"spectrum texture", "albedo", "", "layer albedo; not simulated"},
         {"float texture", "g", "", "layer anisotropy; not simulated"},
         {"integer", "maxdepth", "", "layer random-walk depth; not simulated"},
         {"integer", "nsamples", "", "layer samples; not simulated"},
         {"float texture", "eta", "", "coating index (1.5); not simulated beyond 1.5"}});
    return kInfo;
}
const PluginInfo& mirrorInfo() {
    static const PluginInfo kInfo =
        materialInfo("mirror", "Perfect specular reflection.",
                     {{"spectrum texture", "Kr", "0.9", "reflectance"}});
    return kInfo;
}
const PluginInfo& glassInfo() {
    static const PluginInfo kInfo = materialInfo(
        "glass", "A smooth dielectric: Fresnel-weighted specular reflection and refraction.",
        {{"spectrum texture", "Kr", "1", "reflection scale"},
         {"spectrum texture", "Kt", "1", "transmission scale"},
         {"float texture", "index", "1.5", "index of refraction (pbrt-v2)"},
         {"float texture", "eta", "", "index of refraction (pbrt-v3; overrides index)"},
         {"float texture", "uroughness", "", "rough glass is not simulated: smooth (warning)"},
         {"float texture", "vroughness", "", "rough glass is not simulated: smooth (warning)"},
         {"bool", "remaproughness", "", "ignored (smooth only)"}});
    return kInfo;
}
const PluginInfo& dielectricInfo() {
    static const PluginInfo kInfo = materialInfo(
        "dielectric", "pbrt-v4's dielectric: glass under its v4 name (smooth only).",
        {{"float texture", "eta", "1.5", "index of refraction (a named spectrum is accepted)"},
         {"float texture", "roughness", "", "rough dielectrics are not simulated (warning)"},
         {"float texture", "uroughness", "", "rough dielectrics are not simulated (warning)"},
         {"float texture", "vroughness", "", "rough dielectrics are not simulated (warning)"},
         {"bool", "remaproughness", "", "ignored (smooth only)"}});
    return kInfo;
}
const PluginInfo& metalInfo() {
    static const PluginInfo kInfo = materialInfo(
        "metal",
        "A conductor: Trowbridge-Reitz reflection with the Fresnel term of eta + ik (RGB); "
        "specular when the roughness is 0.",
        {{"spectrum texture", "eta", "0.200438 0.924033 1.10221",
          "real index (default: copper); .spd files are reduced to RGB"},
         {"spectrum texture", "k", "3.91295 2.45285 2.14219", "absorption (default: copper)"},
         {"float texture", "roughness", "0.01", "roughness"},
         {"float texture", "uroughness", "", "roughness in u (the mean of u and v is used)"},
         {"float texture", "vroughness", "", "roughness in v"},
         {"bool", "remaproughness", "true", "as plastic"}});
    return kInfo;
}
const PluginInfo& conductorInfo() {
    static const PluginInfo kInfo = materialInfo(
        "conductor", "pbrt-v4's conductor: metal under its v4 name.",
        {{"spectrum texture", "eta", "metal-Cu-eta", "real index (default: copper)"},
         {"spectrum texture", "k", "metal-Cu-k", "absorption (default: copper)"},
         {"spectrum texture", "reflectance", "",
          "if given, the conductor of this normal-incidence reflectance (eta 1, k = 2 sqrt(r) / "
          "sqrt(1 - r), as pbrt-v4; eta and k unused)"},
         {"float texture", "roughness", "0", "roughness"},
         {"float texture", "uroughness", "", "roughness in u (the mean of u and v is used)"},
         {"float texture", "vroughness", "", "roughness in v"},
         {"bool", "remaproughness", "true", "alpha = sqrt(roughness) (pbrt-v4)"}});
    return kInfo;
}

const PluginInfo* tableFor(const std::string& type) {
    for (const PluginInfo* info : materialTables())
        if (info->name == type) return info;
    return nullptr;
}

using RGBTex = std::shared_ptr<const RGBTexture>;
using FloatTex = std::shared_ptr<const FloatTexture>;

RGB clamp01(const RGB& c) {
    return glm::clamp(c, RGB(0.0f), RGB(1.0f));
}

class MatteMaterial final : public Material {
  public:
    MatteMaterial(RGBTex kd, FloatTex sigma) : kd_(std::move(kd)), sigma_(std::move(sigma)) {}
    std::optional<RGB> diffuseReflectance(const TextureContext& at) const override {
        return clamp01(kd_->evaluate(at));
    }
    BSDF bsdf(const TextureContext& at, const glm::vec3& ns, const glm::vec3& ng) const override {
        BSDF b(ns, ng);
        Lobe lobe;
        lobe.color = clamp01(kd_->evaluate(at));
        const float sigma = sigma_ ? std::clamp(sigma_->evaluate(at), 0.0f, 90.0f) : 0.0f;
        if (sigma > 0) {
            const float s = sigma * kPi / 180, s2 = s * s;
            lobe.kind = Lobe::Kind::OrenNayar;
            lobe.orenA = 1 - s2 / (2 * (s2 + 0.33f));
            lobe.orenB = 0.45f * s2 / (s2 + 0.09f);
        }
        if (!isBlack(lobe.color)) b.add(lobe);
        return b;
    }

  private:
    RGBTex kd_;
    FloatTex sigma_;
};

class PlasticMaterial final : public Material {
  public:
    // alphaOf maps the roughness texture's value to a Trowbridge-Reitz alpha.
    // eta: the gloss's Fresnel index. pbrt-v2/v3's plastic builds FresnelDielectric(1.5, 1),
    // from inside the coating out: eta 1/1.5, total reflection past 41.8 degrees at the
    // microfacet, which is what its highlights look like; coateddiffuse uses 1.5.
    PlasticMaterial(RGBTex kd, RGBTex ks, FloatTex roughness, float (*alphaOf)(float), float eta)
        : kd_(std::move(kd)),
          ks_(std::move(ks)),
          roughness_(std::move(roughness)),
          alphaOf_(alphaOf),
          eta_(eta) {}
    std::optional<RGB> diffuseReflectance(const TextureContext& at) const override {
        return clamp01(kd_->evaluate(at));
    }
    BSDF bsdf(const TextureContext& at, const glm::vec3& ns, const glm::vec3& ng) const override {
        BSDF b(ns, ng);
        Lobe diffuse;
        diffuse.color = clamp01(kd_->evaluate(at));
        if (!isBlack(diffuse.color)) b.add(diffuse);
        Lobe gloss;
        gloss.kind = Lobe::Kind::MicrofacetDielectric;
        gloss.color = clamp01(ks_->evaluate(at));
        gloss.eta = RGB(eta_);
        gloss.alpha = std::max(alphaOf_(roughness_->evaluate(at)), 1e-3f);
        if (!isBlack(gloss.color)) b.add(gloss);
        return b;
    }

  private:
    RGBTex kd_, ks_;
    FloatTex roughness_;
    float (*alphaOf_)(float);
    float eta_;
};

class MirrorMaterial final : public Material {
  public:
    explicit MirrorMaterial(RGBTex kr) : kr_(std::move(kr)) {}
    BSDF bsdf(const TextureContext& at, const glm::vec3& ns, const glm::vec3& ng) const override {
        BSDF b(ns, ng);
        Lobe lobe;
        lobe.kind = Lobe::Kind::SpecularReflection;
        lobe.color = clamp01(kr_->evaluate(at));
        if (!isBlack(lobe.color)) b.add(lobe);
        return b;
    }

  private:
    RGBTex kr_;
};

class GlassMaterial final : public Material {
  public:
    GlassMaterial(RGBTex kr, RGBTex kt, FloatTex eta)
        : kr_(std::move(kr)), kt_(std::move(kt)), eta_(std::move(eta)) {}
    BSDF bsdf(const TextureContext& at, const glm::vec3& ns, const glm::vec3& ng) const override {
        BSDF b(ns, ng);
        Lobe lobe;
        lobe.kind = Lobe::Kind::SpecularDielectric;
        lobe.color = clamp01(kr_->evaluate(at));
        lobe.color2 = clamp01(kt_->evaluate(at));
        lobe.eta = RGB(std::max(eta_->evaluate(at), 1e-3f));
        b.add(lobe);
        return b;
    }

  private:
    RGBTex kr_, kt_;
    FloatTex eta_;
};

class MetalMaterial final : public Material {
  public:
    MetalMaterial(RGBTex eta, RGBTex k, RGBTex reflectance, FloatTex roughness,
                  float (*alphaOf)(float))
        : eta_(std::move(eta)),
          k_(std::move(k)),
          reflectance_(std::move(reflectance)),
          roughness_(std::move(roughness)),
          alphaOf_(alphaOf) {}
    BSDF bsdf(const TextureContext& at, const glm::vec3& ns, const glm::vec3& ng) const override {
        BSDF b(ns, ng);
        Lobe lobe;
        lobe.color = RGB(1.0f);
        if (reflectance_) {
            // pbrt-v4: eta = 1 and k = 2 sqrt(r) / sqrt(1 - r), the conductor whose
            // normal-incidence reflectance is r.
            const RGB r = glm::clamp(reflectance_->evaluate(at), RGB(0.0f), RGB(0.9999f));
            lobe.eta = RGB(1.0f);
            lobe.k = 2.0f * glm::sqrt(r) / glm::sqrt(RGB(1.0f) - r);
        } else {
            lobe.eta = glm::max(eta_->evaluate(at), RGB(1e-3f));
            lobe.k = glm::max(k_->evaluate(at), RGB(0.0f));
        }
        const float roughness = roughness_->evaluate(at);
        if (roughness <= 0) {
            lobe.kind = Lobe::Kind::SpecularConductor;
        } else {
            lobe.kind = Lobe::Kind::MicrofacetConductor;
            lobe.alpha = std::max(alphaOf_(roughness), 1e-3f);
        }
        b.add(lobe);
        return b;
    }

  private:
    RGBTex eta_, k_, reflectance_;
    FloatTex roughness_;
    float (*alphaOf_)(float);
};

class PassThroughMaterial final : public Material {
  public:
    BSDF bsdf(const TextureContext&, const glm::vec3& ns, const glm::vec3& ng) const override {
        return BSDF(ns, ng);
    }
    bool passThrough() const override { return true; }
};

float alphaV2(float r) {
    return roughnessToAlphaV2(r);
}
float alphaV3(float r) {
    return roughnessToAlphaV3(r);
}
float alphaV4(float r) {
    return std::sqrt(std::max(r, 0.0f));
}
float alphaRaw(float r) {
    return r;
}

// The mean of uroughness and vroughness where given (anisotropy is not simulated), else
// roughness.
FloatTex roughnessOf(const PluginParams& p, const TextureLibrary& textures, const ParamSet& raw,
                     float fallback) {
    const bool hasU = p.info().findParam("uroughness") && p.has("uroughness");
    const bool hasV = p.info().findParam("vroughness") && p.has("vroughness");
    if (!hasU && !hasV) return textures.floatParameter(raw, "roughness", fallback);
    FloatTex base = p.info().findParam("roughness")
                        ? textures.floatParameter(raw, "roughness", fallback)
                        : std::make_shared<ConstantTexture<float>>(fallback);
    FloatTex u = hasU ? textures.floatParameter(raw, "uroughness", fallback) : base;
    FloatTex v = hasV ? textures.floatParameter(raw, "vroughness", fallback) : base;
    class Mean final : public FloatTexture {
      public:
        Mean(FloatTex a, FloatTex b) : a_(std::move(a)), b_(std::move(b)) {}
        float evaluate(const TextureContext& c) const override {
            return 0.5f * (a_->evaluate(c) + b_->evaluate(c));
        }

      private:
        FloatTex a_, b_;
    };
    return std::make_shared<Mean>(u, v);
}

RGB defaultOf(const PluginInfo& info, const char* name) {
    const ParamSpec* s = info.findParam(name);
    if (!s || s->defaultValue.empty()) return RGB(0.0f);
    if (std::optional<RGB> named = namedSpectrum(s->defaultValue)) return *named;
    std::vector<float> v;
    size_t start = 0;
    const std::string& text = s->defaultValue;
    while (start < text.size()) {
        size_t end = text.find(' ', start);
        if (end == std::string::npos) end = text.size();
        if (end > start) v.push_back(std::stof(text.substr(start, end - start)));
        start = end + 1;
    }
    if (v.size() == 1) return RGB(v[0]);
    return v.size() >= 3 ? RGB(v[0], v[1], v[2]) : RGB(0.0f);
}

float floatDefaultOf(const PluginInfo& info, const char* name) {
    const ParamSpec* s = info.findParam(name);
    return s && !s->defaultValue.empty() ? std::stof(s->defaultValue) : 0.0f;
}

}  // namespace

const std::vector<const PluginInfo*>& materialTables() {
    static const std::vector<const PluginInfo*> kTables = {
        &matteInfo(), &diffuseInfo(),    &plasticInfo(), &coatedDiffuseInfo(), &mirrorInfo(),
        &glassInfo(), &dielectricInfo(), &metalInfo(),   &conductorInfo()};
    return kTables;
}

std::unique_ptr<Material> defaultMaterial() {
    return std::make_unique<MatteMaterial>(std::make_shared<ConstantTexture<RGB>>(RGB(0.5f)),
                                           nullptr);
}

std::unique_ptr<Material> createMaterial(const MaterialDesc& desc, const TextureLibrary& textures,
                                         Diagnostics& diag, int pbrtVersion) {
    float (*alphaV2orV3)(float) = pbrtVersion == 3 ? alphaV3 : alphaV2;
    const std::string& type = desc.type;
    if (type.empty() || type == "none" || type == "interface") {
        desc.params.markAllUsed();
        return std::make_unique<PassThroughMaterial>();
    }
    const PluginInfo* info = tableFor(type);
    const ParamSet& raw = desc.params;
    const std::string& dir = desc.baseDirectory;
    if (!info) {
        // Not simulated: matte with the material's diffuse colour where it has one.
        RGBTex kd = std::make_shared<ConstantTexture<RGB>>(RGB(0.5f));
        for (const char* name : {"Kd", "reflectance"}) {
            const Param* p = raw.find(name);
            if (p && (p->type == ParamType::Texture || p->type == ParamType::RGB ||
                      p->type == ParamType::Spectrum || p->type == ParamType::XYZ ||
                      p->type == ParamType::Blackbody)) {
                kd = textures.rgbParameter(raw, name, RGB(0.5f), dir);
                break;
            }
        }
        raw.markAllUsed();
        diag.warningOnce("material-fallback:" + type, desc.location,
                         "material '" + type + "' is not simulated; it is rendered as matte" +
                             (raw.has("Kd") || raw.has("reflectance") ? " with its diffuse colour"
                                                                      : " (Kd 0.5)") +
                             " (and so is every other '" + type + "' material)");
        return std::make_unique<MatteMaterial>(kd, nullptr);
    }
    // glass/dielectric take a named spectrum for eta ("spectrum eta" "glass-BK7", pbrt-v4),
    // which the table's "float texture eta" would reject: check it as a spectrum there.
    const Param* namedEta = type == "glass" || type == "dielectric" ? raw.find("eta") : nullptr;
    if (namedEta && namedEta->type == ParamType::Spectrum) {
        PluginInfo spectralEta = *info;
        for (ParamSpec& spec : spectralEta.params)
            if (spec.name == "eta") spec.type = "spectrum";
        checkParameters(raw, spectralEta, desc.location, diag);
    } else {
        checkParameters(raw, *info, desc.location, diag);
    }
    PluginParams p(raw, *info, desc.location);
    for (const char* bump : {"bumpmap", "displacement", "normalmap"})
        if (p.has(bump)) {
            raw.markUsed(bump);
            diag.warningOnce(std::string("bump:") + bump, p.locationOf(bump),
                             std::string("'") + bump + "' is not simulated (no bump mapping)");
        }
    auto rgb = [&](const char* name) {
        return textures.rgbParameter(raw, name, defaultOf(*info, name), dir);
    };
    auto flt = [&](const char* name) {
        return textures.floatParameter(raw, name, floatDefaultOf(*info, name));
    };
    for (const char* ignored : {"thickness", "albedo", "g", "maxdepth", "nsamples"})
        if (info->findParam(ignored)) raw.markUsed(ignored);

    if (type == "matte") return std::make_unique<MatteMaterial>(rgb("Kd"), flt("sigma"));
    if (type == "diffuse") return std::make_unique<MatteMaterial>(rgb("reflectance"), nullptr);
    if (type == "plastic")
        return std::make_unique<PlasticMaterial>(
            rgb("Kd"), rgb("Ks"), flt("roughness"),
            p.getBool("remaproughness") ? alphaV2orV3 : alphaRaw, 1 / 1.5f);
    if (type == "coateddiffuse") {
        diag.warningOnce("material-approx:coateddiffuse", desc.location,
                         "material 'coateddiffuse' is approximated by 'plastic' (Kd = "
                         "reflectance, Ks = 1, the coating's Fresnel term of index 1.5)");
        if (p.has("eta")) raw.markUsed("eta");
        return std::make_unique<PlasticMaterial>(
            rgb("reflectance"), std::make_shared<ConstantTexture<RGB>>(RGB(1.0f)),
            roughnessOf(p, textures, raw, 0.0f), p.getBool("remaproughness") ? alphaV4 : alphaRaw,
            1.5f);
    }
    if (type == "mirror") return std::make_unique<MirrorMaterial>(rgb("Kr"));
    if (type == "glass" || type == "dielectric") {
        for (const char* rough : {"roughness", "uroughness", "vroughness"})
            if (info->findParam(rough) && p.has(rough)) {
                raw.markUsed(rough);
                diag.warningOnce(
                    "rough-dielectric", p.locationOf(rough),
                    "rough dielectrics are not simulated; '" + type + "' is smooth glass");
            }
        if (info->findParam("remaproughness")) raw.markUsed("remaproughness");
        FloatTex eta;
        const Param* etaParam = raw.find("eta");
        if (etaParam && etaParam->type == ParamType::Spectrum) {
            // pbrt-v4 named glasses ("glass-BK7"): their RGB mean.
            const RGB c = spectrumParameter(*etaParam, dir);
            eta = std::make_shared<ConstantTexture<float>>((c.r + c.g + c.b) / 3);
        } else if (type == "glass" && !raw.has("eta")) {
            eta = flt("index");
        } else {
            if (type == "glass") raw.markUsed("index");
            eta = textures.floatParameter(raw, "eta", 1.5f);
        }
        if (type == "dielectric")
            return std::make_unique<GlassMaterial>(
                std::make_shared<ConstantTexture<RGB>>(RGB(1.0f)),
                std::make_shared<ConstantTexture<RGB>>(RGB(1.0f)), eta);
        return std::make_unique<GlassMaterial>(rgb("Kr"), rgb("Kt"), eta);
    }
    // metal, conductor
    RGBTex reflectance;
    if (type == "conductor" && p.has("reflectance")) {
        reflectance = rgb("reflectance");
        raw.markUsed("eta");
        raw.markUsed("k");
    }
    const bool remap = p.getBool("remaproughness");
    float (*alphaOf)(float) = remap ? (type == "metal" ? alphaV2orV3 : alphaV4) : alphaRaw;
    return std::make_unique<MetalMaterial>(
        rgb("eta"), rgb("k"), reflectance,
        roughnessOf(p, textures, raw, floatDefaultOf(*info, "roughness")), alphaOf);
}

}  // namespace pbrt
