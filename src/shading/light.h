// Lights: point, spot, distant, diffuse area lights on shapes, and infinite lights (constant or
// an OpenEXR latitude-longitude map, importance-sampled by luminance times sin(theta)).
//
// Each light type has a parameter table (a PluginInfo with noun "light").
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "core/geometry/mesh.h"
#include "core/plugin/plugin.h"
#include "core/scene/scene_description.h"
#include "shading/spectrum.h"
#include "shading/warp.h"

namespace pbrt {

struct LightSample {
    glm::vec3 wi{0.0f};     // towards the light
    RGB radiance{0.0f};     // incident radiance (or intensity / distance^2 for delta lights)
    float pdf = 0;          // solid-angle density (1 for delta lights)
    glm::vec3 point{0.0f};  // the point on the light (unused when atInfinity)
    glm::vec3 lightNormal{0.0f};
    bool atInfinity = false;
};

// What an infinite light is made of, for precomputed radiance transfer (which projects it into
// its own basis): the latitude-longitude texels (top row first; empty for a constant light),
// the radiance scale, and the light-to-world rotation.
struct EnvironmentData {
    int width = 0, height = 0;
    const std::vector<RGB>* texels = nullptr;
    RGB scale{1.0f};
    glm::dmat3 lightToWorld{1.0};
};

class Light {
  public:
    virtual ~Light() = default;
    // A direction towards the light from p. False if it sends nothing to p.
    virtual bool sample(const glm::vec3& p, const glm::vec2& u, LightSample* out) const = 0;
    // Point and directional lights cannot be hit by rays (no MIS with BSDF sampling).
    virtual bool isDelta() const { return false; }
    // Lights at infinity that rays escaping the scene see (infinite lights).
    virtual bool isInfinite() const { return false; }
    // For infinite lights: the map and its placement (see EnvironmentData).
    virtual std::optional<EnvironmentData> environment() const { return std::nullopt; }
    // Radiance along a ray that escapes the scene in direction w (infinite lights only).
    virtual RGB escaped(const glm::vec3& /*w*/) const { return RGB(0.0f); }
    // Solid-angle density of sample() choosing direction w from p, for a ray from p that
    // escapes (infinite lights) ...
    virtual float pdfEscaped(const glm::vec3& /*p*/, const glm::vec3& /*w*/) const { return 0; }
    // ... or that hits this (area) light at point q with normal n.
    virtual float pdfHit(const glm::vec3& /*p*/, const glm::vec3& /*q*/,
                         const glm::vec3& /*n*/) const {
        return 0;
    }
    // The samples a direct-lighting estimate takes of this light (the scene's nsamples).
    int sampleCount() const { return samples_; }
    void setSampleCount(int n) { samples_ = std::max(n, 1); }
    // Called once the scene's geometry is known (distant and infinite lights need its size).
    virtual void bindScene(const glm::vec3& /*centre*/, float /*radius*/) {}

  private:
    int samples_ = 1;
};

// A diffuse emitter covering one shape: the triangles of a mesh, or an analytic sphere / disk.
class AreaLight final : public Light {
  public:
    // radiance L, emitted on the side of the surface normal unless twoSided.
    AreaLight(const RGB& radiance, bool twoSided) : radiance_(radiance), twoSided_(twoSided) {}
    // Emission over a triangle mesh; flip reverses the surface normal (ReverseOrientation,
    // or a handedness-swapping transform). Returns false if its area is 0.
    bool bindMesh(const TriangleMesh& mesh, bool flip);
    // Emission over an analytic full sphere or a disk (sampled exactly). False if the quadric
    // cannot be sampled exactly (a partial sphere, a non-uniform scale): bind its tessellation
    // with bindMesh, after projectOnto(quadric) so that samples lie on the exact surface.
    bool bindQuadric(const Quadric& quadric, bool flip);
    void projectOnto(const Quadric& quadric) {
        if (quadric.kind == Quadric::Kind::Sphere) sphere_ = &quadric;
    }

    bool sample(const glm::vec3& p, const glm::vec2& u, LightSample* out) const override;
    float pdfHit(const glm::vec3& p, const glm::vec3& q, const glm::vec3& n) const override;
    // Radiance leaving a point with surface normal n in direction w.
    RGB emitted(const glm::vec3& n, const glm::vec3& w) const {
        return twoSided_ || glm::dot(n, w) > 0 ? radiance_ : RGB(0.0f);
    }
    float area() const { return area_; }

  private:
    enum class Kind { Triangles, Sphere, Disk } kind_ = Kind::Triangles;
    RGB radiance_;
    bool twoSided_;
    float area_ = 0;
    bool flip_ = false;
    // Triangles (world space) and their area distribution.
    std::vector<glm::vec3> positions_;
    Distribution1D triangleAreas_;
    // Sphere: world-space centre and radius; disk: world frame, radii and phiMax.
    glm::vec3 centre_{0.0f};
    float radius_ = 0, innerRadius_ = 0, phiMax_ = 0;
    ShadingFrame diskFrame_;
    const Quadric* sphere_ = nullptr;  // tessellated sphere whose exact surface samples lie on
};

// Builds the non-area lights of the description (LightSource), each with its parameters
// checked against its table; unknown types warn and are skipped. Image files are read here.
std::vector<std::unique_ptr<Light>> createLights(const SceneDescription& scene,
                                                 Diagnostics& diagnostics);
// The radiance and sidedness of an AreaLightSource, checked against its table.
struct AreaLightParams {
    RGB radiance{1.0f};
    bool twoSided = false;
    int samples = 1;
};
AreaLightParams areaLightParams(const LightDesc& desc, Diagnostics& diagnostics);

const std::vector<const PluginInfo*>& lightTables();

// The latitude-longitude convention of infinite lights, in the light's own space: theta from
// +z (the top row of the image), phi = atan2(y, x) from +x (the left column), s = phi / 2 pi,
// t = theta / pi.
glm::vec2 directionToLatLong(const glm::vec3& w);
glm::vec3 latLongToDirection(const glm::vec2& st);

}  // namespace pbrt
