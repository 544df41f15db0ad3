#include "shading/light.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "core/geometry/transform.h"
#include "core/image/image_io.h"
#include "core/plugin/loader.h"
#include "core/runtime/stats.h"

namespace pbrt {

namespace {

PluginInfo lightInfo(std::string name, std::string summary, std::vector<ParamSpec> params) {
    params.push_back({"spectrum", "scale", "1",
                      "multiplies the emission (a number, pbrt-v4; or a colour, pbrt-v2/v3)"});
    PluginInfo info{
        PluginCategory::Integrator, std::move(name), std::move(summary), std::move(params), {}, {}};
    info.noun = "light";
    return info;
}

const PluginInfo& pointInfo() {
    static const PluginInfo kInfo = lightInfo(
        "point", "An isotropic point light.",
        {{"spectrum", "I", "1 1 1", "radiant intensity"},
         {"point3", "from", "0 0 0", "position (light space)"},
         {"float", "power", "", "pbrt-v4 normalization by power; not simulated (warning)"}});
    return kInfo;
}
const PluginInfo& spotInfo() {
    static const PluginInfo kInfo = lightInfo(
        "spot", "A point light in a cone, with a smooth falloff at its edge (pbrt's spot).",
        {{"spectrum", "I", "1 1 1", "radiant intensity on the axis"},
         {"point3", "from", "0 0 0", "position"},
         {"point3", "to", "0 0 1", "the cone points from 'from' to 'to'"},
         {"float", "coneangle", "30", "half-angle of the cone, degrees"},
         {"float", "conedeltaangle", "5", "width of the falloff inside the cone's edge, degrees"},
         {"float", "power", "", "pbrt-v4 normalization by power; not simulated (warning)"}});
    return kInfo;
}
const PluginInfo& distantInfo() {
    static const PluginInfo kInfo = lightInfo(
        "distant", "A directional light: radiance L arriving from the direction from - to.",
        {{"spectrum", "L", "1 1 1", "radiance"},
         {"point3", "from", "0 0 0", "with 'to': the direction light comes from"},
         {"point3", "to", "0 0 1", "see 'from'"},
         {"float", "illuminance", "", "pbrt-v4 normalization; not simulated (warning)"}});
    return kInfo;
}
const PluginInfo& infiniteInfo() {
    static const PluginInfo kInfo =
        lightInfo("infinite",
                  "Light from every direction at infinity: constant L, or L times an OpenEXR "
                  "latitude-longitude map (importance-sampled).",
                  {{"spectrum", "L", "1 1 1", "radiance (multiplies the map)"},
                   {"string", "mapname", "", "latitude-longitude OpenEXR map (pbrt-v2/v3)"},
                   {"string", "filename", "", "the map (pbrt-v4 name; read as latitude-longitude)"},
                   {"integer", "nsamples", "1", "samples per direct-lighting estimate"},
                   {"integer", "samples", "", "pbrt-v3's name for nsamples"},
                   {"float", "illuminance", "", "pbrt-v4 normalization; not simulated (warning)"},
                   {"point3", "portal", "", "pbrt-v4 portal; not simulated (warning)"}});
    return kInfo;
}
const PluginInfo& areaInfo() {
    static const PluginInfo kInfo = lightInfo(
        "area",
        "A diffuse emitter on the shapes that follow it (AreaLightSource): triangle meshes, "
        "spheres and disks. 'diffuse' is its pbrt-v4 name.",
        {{"spectrum", "L", "1 1 1", "emitted radiance"},
         {"bool", "twosided", "false", "emit on both sides (default: the surface normal's side)"},
         {"integer", "nsamples", "1", "samples per direct-lighting estimate"},
         {"integer", "samples", "", "pbrt-v3's name for nsamples"},
         {"float", "power", "", "pbrt-v4 normalization by power; not simulated (warning)"},
         {"string", "filename", "", "pbrt-v4 image emission; not simulated (warning)"}});
    return kInfo;
}

const PluginInfo* tableFor(const std::string& type) {
    for (const PluginInfo* info : lightTables())
        if (info->name == type) return info;
    return nullptr;
}

RGB spectrumOr(const PluginParams& p, const char* name, const RGB& fallback,
               const std::string& dir) {
    const Param* param = p.raw().find(name);
    return param ? spectrumParameter(*param, dir) : fallback;
}

// nsamples, or pbrt-v3's samples.
int sampleCountOf(const PluginParams& p) {
    return std::max(1, p.has("samples") ? p.getInt("samples") : p.getInt("nsamples"));
}

void warnUnsimulated(const PluginParams& p, Diagnostics& diag, const std::string& type,
                     std::initializer_list<const char*> names) {
    for (const char* name : names)
        if (p.info().findParam(name) && p.has(name)) {
            p.raw().markUsed(name);
            diag.warningOnce(std::string("light-param:") + type + name, p.locationOf(name),
                             "light '" + type + "': '" + name + "' is not simulated");
        }
}

class PointLight final : public Light {
  public:
    PointLight(const glm::vec3& position, const RGB& intensity)
        : position_(position), intensity_(intensity) {}
    bool isDelta() const override { return true; }
    bool sample(const glm::vec3& p, const glm::vec2&, LightSample* out) const override {
        const glm::vec3 d = position_ - p;
        const float d2 = glm::dot(d, d);
        if (!(d2 > 0)) return false;
        out->wi = d / std::sqrt(d2);
        out->radiance = intensity_ / d2;
        out->pdf = 1;
        out->point = position_;
        out->atInfinity = false;
        return true;
    }

  private:
    glm::vec3 position_;
    RGB intensity_;
};

class SpotLight final : public Light {
  public:
    SpotLight(const glm::vec3& position, const glm::vec3& axis, const RGB& intensity,
              float cosTotal, float cosFalloffStart)
        : position_(position),
          axis_(axis),
          intensity_(intensity),
          cosTotal_(cosTotal),
          cosFalloffStart_(cosFalloffStart) {}
    bool isDelta() const override { return true; }
    bool sample(const glm::vec3& p, const glm::vec2&, LightSample* out) const override {
        const glm::vec3 d = position_ - p;
        const float d2 = glm::dot(d, d);
        if (!(d2 > 0)) return false;
        out->wi = d / std::sqrt(d2);
        const float falloff = this->falloff(glm::dot(-out->wi, axis_));
        if (falloff <= 0) return false;
        out->radiance = intensity_ * falloff / d2;
        out->pdf = 1;
        out->point = position_;
        out->atInfinity = false;
        return true;
    }

  private:
    float falloff(float cosTheta) const {
        if (cosTheta < cosTotal_) return 0;
        if (cosTheta >= cosFalloffStart_) return 1;
        const float delta = (cosTheta - cosTotal_) / (cosFalloffStart_ - cosTotal_);
        return (delta * delta) * (delta * delta);
    }
    glm::vec3 position_, axis_;
    RGB intensity_;
    float cosTotal_, cosFalloffStart_;
};

class DistantLight final : public Light {
  public:
    DistantLight(const glm::vec3& towardsLight, const RGB& radiance)
        : towardsLight_(towardsLight), radiance_(radiance) {}
    bool isDelta() const override { return true; }
    bool sample(const glm::vec3&, const glm::vec2&, LightSample* out) const override {
        out->wi = towardsLight_;
        out->radiance = radiance_;
        out->pdf = 1;
        out->atInfinity = true;
        return true;
    }

  private:
    glm::vec3 towardsLight_;
    RGB radiance_;
};

class InfiniteLight final : public Light {
  public:
    InfiniteLight(const RGB& scale, const Mat4& lightToWorld, RGBImage map)
        : scale_(scale),
          lightToWorld_(glm::dmat3(lightToWorld)),
          worldToLight_(glm::inverse(glm::dmat3(lightToWorld))) {
        width_ = map.width;
        height_ = map.height;
        texels_ = std::move(map.pixels);
        if (texels_.empty()) return;
        for (RGB& c : texels_)
            if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b))
                c = RGB(0.0f);
            else
                c = glm::max(c, RGB(0.0f));
        // Density proportional to luminance * sin(theta) per texel, with a floor (a small
        // fraction of the mean) so that no direction the map lights has density 0.
        std::vector<float> weights(texels_.size());
        double sum = 0;
        for (int y = 0; y < height_; ++y) {
            const float sinTheta =
                std::sin(kPi * (static_cast<float>(y) + 0.5f) / static_cast<float>(height_));
            for (int x = 0; x < width_; ++x) {
                const size_t i = static_cast<size_t>(y) * width_ + x;
                weights[i] = luminance(texels_[i]) * sinTheta;
                sum += weights[i];
            }
        }
        const float floor = static_cast<float>(1e-3 * sum / static_cast<double>(weights.size()));
        for (float& w : weights) w = std::max(w, floor > 0 ? floor : 1.0f);
        distribution_ = Distribution2D(weights, width_, height_);
    }

    bool isInfinite() const override { return true; }
    std::optional<EnvironmentData> environment() const override {
        EnvironmentData e;
        e.width = width_;
        e.height = height_;
        e.texels = &texels_;
        e.scale = scale_;
        e.lightToWorld = lightToWorld_;
        return e;
    }
    bool sample(const glm::vec3&, const glm::vec2& u, LightSample* out) const override {
        glm::vec3 local;
        float pdf;
        if (texels_.empty()) {
            local = uniformSphere(u);
            pdf = kUniformSpherePdf;
        } else {
            float pdfST = 0;
            const glm::vec2 st = distribution_.sample(u, &pdfST);
            local = latLongToDirection(st);
            const float sinTheta = std::sin(kPi * st.y);
            if (!(pdfST > 0) || !(sinTheta > 0)) return false;
            pdf = pdfST / (2 * kPi * kPi * sinTheta);
        }
        out->wi = glm::normalize(glm::vec3(lightToWorld_ * glm::dvec3(local)));
        out->radiance = lookupLocal(local);
        out->pdf = pdf;
        out->atInfinity = true;
        return pdf > 0;
    }

    RGB escaped(const glm::vec3& w) const override {
        return lookupLocal(glm::normalize(glm::vec3(worldToLight_ * glm::dvec3(w))));
    }

    float pdfEscaped(const glm::vec3&, const glm::vec3& w) const override {
        if (texels_.empty()) return kUniformSpherePdf;
        const glm::vec3 local = glm::normalize(glm::vec3(worldToLight_ * glm::dvec3(w)));
        const glm::vec2 st = directionToLatLong(local);
        const float sinTheta = std::sin(kPi * st.y);
        if (!(sinTheta > 0)) return 0;
        return distribution_.pdf(st) / (2 * kPi * kPi * sinTheta);
    }

  private:
    RGB lookupLocal(const glm::vec3& local) const {
        if (texels_.empty()) return scale_;
        // Bilinear, wrapping in phi and clamping in theta.
        const glm::vec2 st = directionToLatLong(local);
        const float x = st.x * static_cast<float>(width_) - 0.5f;
        const float y = st.y * static_cast<float>(height_) - 0.5f;
        const float fx = std::floor(x), fy = std::floor(y);
        const float ax = x - fx, ay = y - fy;
        const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
        auto texel = [&](int i, int j) {
            i = ((i % width_) + width_) % width_;
            j = std::clamp(j, 0, height_ - 1);
            return texels_[static_cast<size_t>(j) * width_ + i];
        };
        return scale_ * ((1 - ax) * (1 - ay) * texel(x0, y0) + ax * (1 - ay) * texel(x0 + 1, y0) +
                         (1 - ax) * ay * texel(x0, y0 + 1) + ax * ay * texel(x0 + 1, y0 + 1));
    }

    RGB scale_;
    glm::dmat3 lightToWorld_, worldToLight_;
    int width_ = 0, height_ = 0;
    std::vector<RGB> texels_;
    Distribution2D distribution_;
};

// Lengths of the three transformed axes agree and they are orthogonal: a similarity.
bool isSimilarity(const Mat4& m, double* scale) {
    const glm::dvec3 x = glm::dvec3(m[0]), y = glm::dvec3(m[1]), z = glm::dvec3(m[2]);
    const double lx = glm::length(x), ly = glm::length(y), lz = glm::length(z);
    const double tolerance = 1e-5 * std::max(lx, std::max(ly, lz));
    const bool equal = std::abs(lx - ly) <= tolerance && std::abs(lx - lz) <= tolerance;
    const bool orthogonal = std::abs(glm::dot(x, y)) <= tolerance * lx &&
                            std::abs(glm::dot(x, z)) <= tolerance * lx &&
                            std::abs(glm::dot(y, z)) <= tolerance * lx;
    *scale = lx;
    return equal && orthogonal && lx > 0 && m[0][3] == 0 && m[1][3] == 0 && m[2][3] == 0;
}

}  // namespace

glm::vec2 directionToLatLong(const glm::vec3& w) {
    // atan2, not acos(z): acos loses most of its precision near the poles (|z| ~ 1), where
    // the density's 1 / sin(theta) then disagrees with the sampled one by up to 1%.
    const float theta = std::atan2(std::sqrt(w.x * w.x + w.y * w.y), w.z);
    float phi = std::atan2(w.y, w.x);
    if (phi < 0) phi += 2 * kPi;
    return {phi / (2 * kPi), theta / kPi};
}

glm::vec3 latLongToDirection(const glm::vec2& st) {
    const float theta = st.y * kPi, phi = st.x * 2 * kPi;
    const float s = std::sin(theta);
    return {s * std::cos(phi), s * std::sin(phi), std::cos(theta)};
}

const std::vector<const PluginInfo*>& lightTables() {
    static const std::vector<const PluginInfo*> kTables = {
        &pointInfo(), &spotInfo(), &distantInfo(), &infiniteInfo(), &areaInfo()};
    return kTables;
}

bool AreaLight::bindMesh(const TriangleMesh& mesh, bool flip) {
    kind_ = Kind::Triangles;
    flip_ = flip;
    positions_.clear();
    std::vector<float> areas;
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        glm::vec3 p[3];
        for (int k = 0; k < 3; ++k) p[k] = mesh.positions[mesh.indices[3 * t + k]];
        glm::vec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        const float area = 0.5f * glm::length(n);
        if (!(area > 0)) continue;
        // The emitting side: the winding's normal, turned towards the shading normals where
        // the mesh has them (as pbrt does), else flipped by ReverseOrientation / handedness.
        if (!mesh.normals.empty()) {
            const glm::vec3 ns = mesh.normals[mesh.indices[3 * t]] +
                                 mesh.normals[mesh.indices[3 * t + 1]] +
                                 mesh.normals[mesh.indices[3 * t + 2]];
            if (glm::dot(n, ns) < 0) std::swap(p[1], p[2]);
        } else if (flip) {
            std::swap(p[1], p[2]);
        }
        positions_.insert(positions_.end(), p, p + 3);
        areas.push_back(area);
    }
    if (areas.empty()) return false;
    double total = 0;
    for (float a : areas) total += a;
    area_ = static_cast<float>(total);
    triangleAreas_ = Distribution1D(std::move(areas));
    return true;
}

bool AreaLight::bindQuadric(const Quadric& q, bool flip) {
    double scale = 1;
    if (!isSimilarity(q.objectToWorld, &scale)) return false;
    flip_ = flip;
    if (q.kind == Quadric::Kind::Sphere) {
        const bool full = q.zMin <= -q.radius && q.zMax >= q.radius && q.phiMax >= 2 * M_PI - 1e-9;
        if (!full) return false;
        kind_ = Kind::Sphere;
        centre_ = glm::vec3(transformPoint(q.objectToWorld, glm::dvec3(0.0)));
        radius_ = static_cast<float>(q.radius * scale);
        area_ = 4 * kPi * radius_ * radius_;
        return radius_ > 0;
    }
    kind_ = Kind::Disk;
    centre_ = glm::vec3(transformPoint(q.objectToWorld, glm::dvec3(0, 0, q.height)));
    radius_ = static_cast<float>(q.radius * scale);
    innerRadius_ = static_cast<float>(std::min(q.innerRadius, q.radius) * scale);
    phiMax_ = static_cast<float>(q.phiMax);
    diskFrame_.s = glm::normalize(glm::vec3(transformVector(q.objectToWorld, glm::dvec3(1, 0, 0))));
    diskFrame_.t = glm::normalize(glm::vec3(transformVector(q.objectToWorld, glm::dvec3(0, 1, 0))));
    diskFrame_.n = glm::normalize(glm::vec3(transformNormal(q.worldToObject, glm::dvec3(0, 0, 1))));
    if (flip) diskFrame_.n = -diskFrame_.n;
    area_ = 0.5f * phiMax_ * (radius_ * radius_ - innerRadius_ * innerRadius_);
    return area_ > 0;
}

bool AreaLight::sample(const glm::vec3& p, const glm::vec2& u, LightSample* out) const {
    glm::vec3 q, n;
    if (kind_ == Kind::Sphere) {
        const glm::vec3 toCentre = centre_ - p;
        const float d2 = glm::dot(toCentre, toCentre);
        const float r2 = radius_ * radius_;
        if (d2 > r2 * 1.0001f) {
            // Uniform in the cone the sphere subtends.
            const float d = std::sqrt(d2);
            const double sin2Max = static_cast<double>(r2) / static_cast<double>(d2);
            const double cosMax = std::sqrt(std::max(0.0, 1 - sin2Max));
            const ShadingFrame frame(toCentre / d);
            const glm::vec3 w = frame.toWorld(uniformCone(u, cosMax));
            // The nearer intersection with the sphere (or the tangent point), in double: far
            // from a small sphere, r^2 - (d^2 - b^2) cancels badly in float.
            const glm::dvec3 toC(toCentre), wd(w);
            const double b = glm::dot(toC, wd);
            const double disc =
                std::max(0.0, static_cast<double>(r2) - (glm::dot(toC, toC) - b * b));
            const double t = b - std::sqrt(disc);
            q = glm::vec3(glm::dvec3(p) + t * wd);
            n = glm::normalize(q - centre_);
            if (flip_) n = -n;
            out->wi = w;
            out->point = q;
            out->lightNormal = n;
            out->radiance = emitted(n, -w);
            out->pdf = static_cast<float>(1 / (2 * M_PI * (1 - cosMax)));
            out->atInfinity = false;
            return out->pdf > 0 && std::isfinite(out->pdf) && !isBlack(out->radiance);
        }
        const glm::vec3 s = uniformSphere(u);
        q = centre_ + radius_ * s;
        n = flip_ ? -s : s;
    } else if (kind_ == Kind::Disk) {
        const float r = std::sqrt(innerRadius_ * innerRadius_ +
                                  u.x * (radius_ * radius_ - innerRadius_ * innerRadius_));
        const float phi = u.y * phiMax_;
        q = centre_ + diskFrame_.s * (r * std::cos(phi)) + diskFrame_.t * (r * std::sin(phi));
        n = diskFrame_.n;
    } else {
        float probability = 0;
        const int t = triangleAreas_.sampleDiscrete(u.x, &probability);
        // Reuse the rest of u.x within the chosen triangle.
        const float cdfLow = triangleAreas_.cdf(t);
        const float ux =
            probability > 0 ? std::clamp((u.x - cdfLow) / probability, 0.0f, 0.99999994f) : 0.5f;
        const glm::vec2 b = uniformTriangle({ux, u.y});
        const glm::vec3* p3 = &positions_[3 * static_cast<size_t>(t)];
        q = b.x * p3[0] + b.y * p3[1] + (1 - b.x - b.y) * p3[2];
        n = glm::normalize(glm::cross(p3[1] - p3[0], p3[2] - p3[0]));
        if (sphere_) {
            // A tessellated sphere (partial, or under a non-uniform scale) that rays meet on its
            // exact surface: the sample moves out radially onto that surface, or its own
            // surface would shadow it.
            const glm::dvec3 local = transformPoint(sphere_->worldToObject, glm::dvec3(q));
            const double len = glm::length(local);
            if (len > 0) {
                const glm::dvec3 onSurface = local * (sphere_->radius / len);
                q = glm::vec3(transformPoint(sphere_->objectToWorld, onSurface));
                glm::vec3 exact(glm::normalize(transformNormal(sphere_->worldToObject, onSurface)));
                n = glm::dot(exact, n) < 0 ? -exact : exact;
            }
        }
    }
    const glm::vec3 d = q - p;
    const float d2 = glm::dot(d, d);
    if (!(d2 > 0)) return false;
    const glm::vec3 w = d / std::sqrt(d2);
    const float cosLight = std::abs(glm::dot(n, w));
    if (!(cosLight > 0)) return false;
    out->wi = w;
    out->point = q;
    out->lightNormal = n;
    out->radiance = emitted(n, -w);
    out->pdf = d2 / (cosLight * area_);
    out->atInfinity = false;
    return std::isfinite(out->pdf) && !isBlack(out->radiance);
}

float AreaLight::pdfHit(const glm::vec3& p, const glm::vec3& q, const glm::vec3& n) const {
    if (kind_ == Kind::Sphere) {
        const glm::vec3 toCentre = centre_ - p;
        const float d2 = glm::dot(toCentre, toCentre);
        const float r2 = radius_ * radius_;
        if (d2 > r2 * 1.0001f) {
            const double cosMax =
                std::sqrt(std::max(0.0, 1 - static_cast<double>(r2) / static_cast<double>(d2)));
            return static_cast<float>(1 / (2 * M_PI * (1 - cosMax)));
        }
    }
    const glm::vec3 d = q - p;
    const float d2 = glm::dot(d, d);
    const float cosLight = std::abs(glm::dot(n, d)) / std::sqrt(d2);
    if (!(cosLight > 0) || !(d2 > 0)) return 0;
    return d2 / (cosLight * area_);
}

AreaLightParams areaLightParams(const LightDesc& desc, Diagnostics& diag) {
    const std::string type = desc.type == "diffuse" ? "area" : desc.type;
    const PluginInfo* info = type == "area" ? &areaInfo() : nullptr;
    AreaLightParams out;
    if (!info) {
        desc.params.markAllUsed();
        diag.warningOnce("arealight:" + desc.type, desc.location,
                         "area light '" + desc.type + "' is not simulated; its shapes do not emit");
        out.radiance = RGB(0.0f);
        return out;
    }
    checkParameters(desc.params, *info, desc.location, diag);
    PluginParams p(desc.params, *info, desc.location);
    warnUnsimulated(p, diag, desc.type, {"filename", "power"});
    out.radiance = spectrumOr(p, "L", RGB(1.0f), desc.baseDirectory) *
                   spectrumOr(p, "scale", RGB(1.0f), desc.baseDirectory);
    out.twoSided = p.getBool("twosided");
    out.samples = sampleCountOf(p);
    if (out.radiance.r < 0 || out.radiance.g < 0 || out.radiance.b < 0)
        p.fail("L", "area light: 'L' must not be negative");
    return out;
}

std::vector<std::unique_ptr<Light>> createLights(const SceneDescription& scene, Diagnostics& diag) {
    std::vector<std::unique_ptr<Light>> lights;
    for (const LightDesc& desc : scene.lights) {
        const PluginInfo* info = tableFor(desc.type);
        if (!info || desc.type == "area") {
            desc.params.markAllUsed();
            diag.warningOnce("light:" + desc.type, desc.location,
                             "light '" + desc.type + "' is not simulated; it is left out");
            continue;
        }
        checkParameters(desc.params, *info, desc.location, diag);
        PluginParams p(desc.params, *info, desc.location);
        const RGB scale = spectrumOr(p, "scale", RGB(1.0f), desc.baseDirectory);
        const Mat4& toWorld = desc.lightToWorld;
        if (!isFinite(toWorld))
            throwSceneError(desc.location,
                            "the transform of light '" + desc.type + "' is not finite");
        std::unique_ptr<Light> light;
        if (desc.type == "point" || desc.type == "spot") {
            warnUnsimulated(p, diag, desc.type, {"power"});
            const RGB intensity = spectrumOr(p, "I", RGB(1.0f), desc.baseDirectory) * scale;
            const glm::dvec3 from = p.getPoint3s("from").at(0);
            const glm::vec3 position(transformPoint(toWorld, from));
            if (desc.type == "point") {
                light = std::make_unique<PointLight>(position, intensity);
            } else {
                const glm::dvec3 to = p.getPoint3s("to").at(0);
                const glm::dvec3 axis = transformVector(toWorld, to - from);
                if (!(glm::length(axis) > 0))
                    p.fail("to", "spot light: 'from' and 'to' must differ");
                const double cone = p.getFloat("coneangle"), delta = p.getFloat("conedeltaangle");
                if (!(cone > 0 && cone <= 180))
                    p.fail("coneangle", "spot light: 'coneangle' must be in (0, 180] degrees");
                const float cosTotal = static_cast<float>(std::cos(cone * M_PI / 180));
                const float cosStart =
                    static_cast<float>(std::cos(std::max(0.0, cone - delta) * M_PI / 180));
                light = std::make_unique<SpotLight>(position, glm::vec3(glm::normalize(axis)),
                                                    intensity, cosTotal,
                                                    std::max(cosStart, cosTotal + 1e-6f));
            }
        } else if (desc.type == "distant") {
            warnUnsimulated(p, diag, desc.type, {"illuminance"});
            const glm::dvec3 from = p.getPoint3s("from").at(0), to = p.getPoint3s("to").at(0);
            const glm::dvec3 towards = transformVector(toWorld, from - to);
            if (!(glm::length(towards) > 0))
                p.fail("to", "distant light: 'from' and 'to' must differ");
            light = std::make_unique<DistantLight>(
                glm::vec3(glm::normalize(towards)),
                spectrumOr(p, "L", RGB(1.0f), desc.baseDirectory) * scale);
        } else {  // infinite
            warnUnsimulated(p, diag, desc.type, {"illuminance", "portal"});
            std::string map = p.getString("mapname");
            const char* mapParam = "mapname";
            if (map.empty()) {
                map = p.getString("filename");
                mapParam = "filename";
            }
            RGBImage image;
            if (!map.empty()) {
                std::filesystem::path path(map);
                if (path.is_relative() && !desc.baseDirectory.empty())
                    path = std::filesystem::path(desc.baseDirectory) / path;
                try {
                    image = readEXR(path.string());
                } catch (const std::exception& e) {
                    p.fail(mapParam, std::string("infinite light: ") + e.what());
                }
                Stats::instance().addFileRead(path.string());
            }
            light = std::make_unique<InfiniteLight>(
                spectrumOr(p, "L", RGB(1.0f), desc.baseDirectory) * scale, toWorld,
                std::move(image));
            light->setSampleCount(sampleCountOf(p));
        }
        lights.push_back(std::move(light));
    }
    return lights;
}

}  // namespace pbrt
