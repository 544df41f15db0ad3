// BSDFs: the scattering functions that the materials build at a surface point.
//
// A BSDF is at most two lobes in a shading frame (z = shading normal). Directions are world
// space, both pointing away from the surface. Reflection and transmission are told apart by
// the geometric normal (as pbrt does), so a shading normal cannot make light leak through.
// Lobes: Lambert and Oren-Nayar diffuse reflection, Trowbridge-Reitz (GGX) microfacet
// reflection with a dielectric or conductor Fresnel term, perfect specular reflection
// (mirror, polished metal) and a smooth dielectric interface (glass: Fresnel-weighted
// reflection and refraction).
#pragma once

#include <glm/vec3.hpp>

#include "shading/spectrum.h"
#include "shading/warp.h"

namespace pbrt {

// Unpolarized Fresnel reflectance of a dielectric interface; cosI is on the incident side
// (negative: the ray arrives from inside, and the indices swap). eta = inside / outside.
float fresnelDielectric(float cosI, float eta);
// Of a conductor with complex index eta + i k (per channel), from a dielectric of index 1.
RGB fresnelConductor(float cosI, const RGB& eta, const RGB& k);

// Trowbridge-Reitz (GGX) microfacet distribution, isotropic.
struct TrowbridgeReitz {
    float alpha = 0.1f;
    float D(const glm::vec3& wh) const;  // wh in the shading frame
    float lambda(const glm::vec3& w) const;
    float G(const glm::vec3& wo, const glm::vec3& wi) const {
        return 1 / (1 + lambda(wo) + lambda(wi));
    }
    glm::vec3 sampleWh(const glm::vec2& u) const;  // density D(wh) |cos theta_h|
};

struct Lobe {
    enum class Kind {
        Lambert,
        OrenNayar,
        MicrofacetDielectric,  // plastic's gloss: Fresnel of eta
        MicrofacetConductor,
        SpecularReflection,  // mirror: color, no Fresnel
        SpecularConductor,
        SpecularDielectric,  // glass: reflection color, transmission color2
    };
    Kind kind = Kind::Lambert;
    RGB color{0.0f};
    RGB color2{0.0f};  // glass transmission
    RGB eta{1.5f}, k{0.0f};
    float alpha = 0.1f;
    float orenA = 1, orenB = 0;

    bool specular() const {
        return kind == Kind::SpecularReflection || kind == Kind::SpecularConductor ||
               kind == Kind::SpecularDielectric;
    }
};

struct BSDFSample {
    glm::vec3 wi{0.0f};
    RGB f{0.0f};
    float pdf = 0;
    bool specular = false;
    bool transmission = false;
};

class BSDF {
  public:
    BSDF() = default;
    // ns: shading normal, ng: geometric normal (both unit; any orientation).
    BSDF(const glm::vec3& ns, const glm::vec3& ng) : frame_(ns), ng_(ng) {}
    void add(const Lobe& lobe) {
        if (count_ < kMaxLobes) lobes_[count_++] = lobe;
    }
    int lobeCount() const { return count_; }
    bool hasNonSpecular() const;
    bool hasSpecular() const;

    // The non-specular lobes (specular ones are zero almost everywhere).
    RGB f(const glm::vec3& wo, const glm::vec3& wi) const;
    float pdf(const glm::vec3& wo, const glm::vec3& wi) const;
    // Samples one lobe (uLobe), then a direction in it. nonSpecularOnly skips specular lobes
    // (direct lighting). Returns false if nothing was sampled.
    bool sample(const glm::vec3& wo, float uLobe, const glm::vec2& u, bool nonSpecularOnly,
                BSDFSample* out) const;
    const glm::vec3& shadingNormal() const { return frame_.n; }
    const glm::vec3& geometricNormal() const { return ng_; }

  private:
    static constexpr int kMaxLobes = 2;
    RGB lobeF(const Lobe& lobe, const glm::vec3& wo, const glm::vec3& wi) const;  // local
    float lobePdf(const Lobe& lobe, const glm::vec3& wo, const glm::vec3& wi) const;
    bool lobeSample(const Lobe& lobe, const glm::vec3& wo, const glm::vec2& u, float uExtra,
                    BSDFSample* out) const;  // local

    ShadingFrame frame_;
    glm::vec3 ng_{0, 0, 1};
    Lobe lobes_[kMaxLobes];
    int count_ = 0;
};

}  // namespace pbrt
