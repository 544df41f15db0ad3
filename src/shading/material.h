// Materials: what a surface's BSDF is, from its textures, at each shaded point.
//
// Simulated: matte / diffuse (Lambert; Oren-Nayar for sigma > 0), plastic (Lambert plus a
// Trowbridge-Reitz gloss with a dielectric Fresnel term; coateddiffuse is approximated by it),
// mirror, glass / dielectric (smooth), metal / conductor (Trowbridge-Reitz with the conductor
// Fresnel term of eta + ik in RGB; specular when roughness is 0). Every other pbrt material
// (measured, substrate, uber, ...) is matte, with one warning per type. "interface" and "none"
// are no surface: rays pass through.
//
// Each material type has a parameter table (a PluginInfo with noun "material").
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/plugin/plugin.h"
#include "core/scene/scene_description.h"
#include "shading/bsdf.h"
#include "shading/texture.h"

namespace pbrt {

class Material {
  public:
    virtual ~Material() = default;
    // The BSDF at a point with shading normal ns and geometric normal ng.
    virtual BSDF bsdf(const TextureContext& at, const glm::vec3& ns, const glm::vec3& ng) const = 0;
    // "interface"/"none": not a surface (rays continue through it).
    virtual bool passThrough() const { return false; }
    // The diffuse reflectance, for diffuse precomputed radiance transfer: matte's Kd, plastic's
    // Kd (its gloss left out); nullopt for materials with no diffuse part.
    virtual std::optional<RGB> diffuseReflectance(const TextureContext& /*at*/) const {
        return std::nullopt;
    }
};

// Builds a material from its description. Unknown and unsimulated types give matte (Kd or
// reflectance if given, else 0.5) with one warning per type; coateddiffuse gives plastic with
// one warning.
// pbrtVersion (guessPbrtVersion) picks pbrt-v2's or v3's roughness remapping.
std::unique_ptr<Material> createMaterial(const MaterialDesc& desc, const TextureLibrary& textures,
                                         Diagnostics& diagnostics, int pbrtVersion = 2);
// pbrt's default material (matte, Kd 0.5).
std::unique_ptr<Material> defaultMaterial();

const std::vector<const PluginInfo*>& materialTables();

// pbrt-v2 roughness (a Blinn exponent's inverse) to a Trowbridge-Reitz alpha: the
// Beckmann-Blinn equivalence alpha = sqrt(2 / (1/r + 2)); pbrt-v4's remapping is
// alpha = sqrt(r).
float roughnessToAlphaV2(float roughness);
// pbrt-v3's remapping (its TrowbridgeReitzDistribution::RoughnessToAlpha, a polynomial in
// ln r).
float roughnessToAlphaV3(float roughness);

}  // namespace pbrt
