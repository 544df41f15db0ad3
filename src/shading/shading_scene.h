// What a shading integrator sees of the scene: surface points with their material and area
// light, the lights, and visibility between points.
//
// Built only by integrators that shade (a visibility run never creates one, so it opens no
// texture or light file): the constructor builds textures, materials and lights from the
// description (reading their files, checking their parameters); bind() attaches area lights
// to the geometry once it exists.
#pragma once

#include <memory>
#include <vector>

#include "core/plugin/plugin.h"
#include "core/plugin/scene.h"
#include "shading/bsdf.h"
#include "shading/light.h"
#include "shading/material.h"
#include "shading/texture.h"

namespace pbrt {

struct SurfacePoint {
    glm::vec3 p{0.0f};
    glm::vec3 ng{0, 0, 1};  // geometric normal, oriented as pbrt orients it (emission side)
    glm::vec3 ns{0, 0, 1};  // shading normal, on ng's side
    glm::vec2 uv{0.0f};
    float t = 0;
    // Where on the geometry: the mesh (for a sphere or disk, its tessellation), the triangle
    // and the barycentrics of its three vertices (-1 / 0 for an exact quadric hit, which has no
    // triangle).
    int mesh = -1, triangle = -1;
    glm::vec3 barycentric{0.0f};
    const Material* material = nullptr;
    const AreaLight* areaLight = nullptr;
    // Radiance the surface emits towards w (0 unless it is an area light).
    RGB emitted(const glm::vec3& w) const {
        return areaLight ? areaLight->emitted(ng, w) : RGB(0.0f);
    }
};

class ShadingScene {
  public:
    // withMaterialsAndLights = false builds geometry lookups only (ambient occlusion): no
    // texture, material or light is created and no file of theirs is opened.
    ShadingScene(const SceneDescription& description, Diagnostics& diagnostics,
                 bool withMaterialsAndLights = true);
    // Attaches area lights to the shapes they were declared on; call once, before rendering.
    void bind(const Geometry& geometry, Diagnostics& diagnostics);

    // The closest surface along the ray, skipping pass-through ("interface") surfaces.
    // Counts the rays it traces into *rays.
    bool intersect(const Scene& scene, Ray ray, SurfacePoint* hit, int64_t* rays) const;
    // A ray leaving surface point `from` in direction w (offset off the surface).
    Ray spawn(const SurfacePoint& from, const glm::vec3& w) const;
    // Whether the segment from the surface point to the light sample is clear.
    bool unoccluded(const Scene& scene, const SurfacePoint& from, const LightSample& light,
                    int64_t* rays) const;

    const std::vector<const Light*>& lights() const { return lights_; }
    // The material of a mesh of the bound geometry (the default material if none).
    const Material& materialOfMesh(int mesh) const;
    const Geometry& geometry() const { return *geometry_; }
    const std::vector<const Light*>& infiniteLights() const { return infinite_; }
    // Radiance of every infinite light along an escaping direction.
    RGB escaped(const glm::vec3& w) const;

  private:
    float offsetFor(const glm::vec3& p) const;

    struct ShapeBinding {
        int material = -1;   // into materials_, -1 = default
        int areaLight = -1;  // into the description's areaLights, -1 = none
        bool reverseOrientation = false;
        bool swapsHandedness = false;
    };
    std::vector<ShapeBinding> shapes_;                          // per SceneDescription::shapes
    std::map<std::string, std::vector<ShapeBinding>> objects_;  // per object, per shape
    std::vector<std::string> instanceObjects_;                  // per instance: its object's name
    std::vector<Mat4> instanceToWorld_;
    std::vector<AreaLightParams> areaLightParams_;

    std::unique_ptr<TextureLibrary> textures_;
    std::vector<std::unique_ptr<Material>> materials_;
    std::unique_ptr<Material> default_;
    std::vector<std::unique_ptr<Light>> ownedLights_;
    std::vector<std::unique_ptr<AreaLight>> areaLights_;
    std::vector<const Light*> lights_, infinite_;

    // Per mesh / per quadric of the bound geometry.
    const Geometry* geometry_ = nullptr;
    std::vector<const Material*> meshMaterial_;
    std::vector<const AreaLight*> meshLight_;
    std::vector<bool> meshFlip_;
    std::vector<bool> quadricFlip_;
    float sceneScale_ = 1;
    bool hasPassThrough_ = false;  // some material is an interface: shadow rays look past it
};

}  // namespace pbrt
