#include "core/plugin/camera_util.h"

namespace pbrt {

ScreenWindow computeScreenWindow(const PluginParams& params, const ImageGeometry& film) {
    double aspect = static_cast<double>(film.xResolution) / film.yResolution;
    if (params.has("frameaspectratio")) {
        double a = params.getFloat("frameaspectratio");
        if (!(a > 0) || !std::isfinite(a))
            params.fail("frameaspectratio", "'float frameaspectratio' must be positive");
        aspect = a;
    }
    ScreenWindow w;
    if (aspect > 1) {
        w = {-aspect, aspect, -1, 1};
    } else {
        w = {-1, 1, -1 / aspect, 1 / aspect};
    }
    if (params.has("screenwindow")) {
        std::vector<double> s = params.getFloats("screenwindow");
        if (s.size() != 4 || !(s[1] != s[0]) || !(s[3] != s[2]))
            params.fail("screenwindow",
                        "'float screenwindow' needs 4 values xmin xmax ymin ymax with "
                        "xmin != xmax and ymin != ymax");
        w = {s[0], s[1], s[2], s[3]};
    }
    return w;
}

glm::dvec2 concentricSampleDisk(double u, double v) {
    double sx = 2 * u - 1, sy = 2 * v - 1;
    if (sx == 0 && sy == 0) return {0, 0};
    double r, theta;
    if (std::abs(sx) > std::abs(sy)) {
        r = sx;
        theta = (M_PI / 4) * (sy / sx);
    } else {
        r = sy;
        theta = (M_PI / 2) - (M_PI / 4) * (sx / sy);
    }
    return {r * std::cos(theta), r * std::sin(theta)};
}

}  // namespace pbrt

#include <glm/geometric.hpp>

namespace pbrt {
Ray cameraToWorldRay(const Mat4& cameraToWorld, const glm::dvec3& origin,
                     const glm::dvec3& direction) {
    Ray ray;
    ray.origin = glm::vec3(transformPoint(cameraToWorld, origin));
    ray.direction = glm::vec3(glm::normalize(transformVector(cameraToWorld, direction)));
    return ray;
}
}  // namespace pbrt

#include <map>

#include "core/hemicube/hemicube.h"

namespace pbrt {
namespace {
// Local directions at the texel centres of one face, computed by the same expression as for
// any sample (so the rays are bit-identical), once per thread, face and resolution.
const std::vector<Vec3>& texelCentreDirections(CubeFace face, int resolution) {
    thread_local std::map<std::pair<int, int>, std::vector<Vec3>> cache;
    std::vector<Vec3>& table = cache[{cubeFaceIndex(face), resolution}];
    if (table.empty()) {
        table.resize(static_cast<size_t>(resolution) * resolution);
        for (int j = 0; j < resolution; ++j)
            for (int i = 0; i < resolution; ++i) {
                const float x = static_cast<float>(i + 0.5), y = static_cast<float>(j + 0.5);
                table[static_cast<size_t>(j) * resolution + i] = cubeFaceDirection(
                    face, x / static_cast<double>(resolution), y / static_cast<double>(resolution));
            }
    }
    return table;
}

// The texel whose centre the sample is at, or -1.
int64_t texelAtCentre(const CameraSample& s, int resolution) {
    const int i = static_cast<int>(s.imageX), j = static_cast<int>(s.imageY);
    if (i < 0 || j < 0 || i >= resolution || j >= resolution) return -1;
    if (s.imageX != static_cast<float>(i + 0.5) || s.imageY != static_cast<float>(j + 0.5))
        return -1;
    return static_cast<int64_t>(j) * resolution + i;
}
}  // namespace

void hemicubeRays(const Mat4& cameraToWorld, bool global, const SampleBlock& block, RayBlock& out) {
    const size_t n = block.samples.size();
    out.rays.resize(n);
    out.weights.assign(n, 1.0f);
    std::optional<CubeFace> face = cubeFaceFromIndex(block.face);
    const int resolution = block.faceResolution;
    if (!face || resolution <= 0) {
        out.weights.assign(n, 0.0f);  // not a face block: no rays
        return;
    }
    const std::vector<Vec3>& centres = texelCentreDirections(*face, resolution);
    const glm::vec3 origin(transformPoint(cameraToWorld, glm::dvec3(0.0)));
    for (size_t k = 0; k < n; ++k) {
        const CameraSample& s = block.samples[k];
        const int64_t texel = texelAtCentre(s, resolution);
        glm::dvec3 d = texel >= 0 ? centres[texel]
                                  : cubeFaceDirection(*face, s.imageX / double(resolution),
                                                      s.imageY / double(resolution));
        // transformVector, inline: the same arithmetic.
        if (!global) d = glm::dvec3(cameraToWorld * glm::dvec4(d, 0.0));
        Ray& ray = out.rays[k];
        ray.origin = origin;
        ray.direction = glm::vec3(glm::normalize(d));
        ray.tMin = 0.0f;
    }
}
}  // namespace pbrt

namespace pbrt {
glm::dvec3 hemisphereDirection(double x, double y, const ImageGeometry& film) {
    double theta = (M_PI / 2) * (y / film.yResolution);
    double phi = 2 * M_PI * (x / film.xResolution);
    return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

void hemisphereRays(const Mat4& cameraToWorld, bool global, const ImageGeometry& film,
                    const SampleBlock& block, RayBlock& out) {
    const size_t n = block.samples.size();
    out.rays.resize(n);
    out.weights.assign(n, 1.0f);
    const glm::dvec3 origin = transformPoint(cameraToWorld, glm::dvec3(0.0));
    for (size_t k = 0; k < n; ++k) {
        glm::dvec3 d = hemisphereDirection(block.samples[k].imageX, block.samples[k].imageY, film);
        if (!global) d = transformVector(cameraToWorld, d);
        Ray& ray = out.rays[k];
        ray.origin = glm::vec3(origin);
        ray.direction = glm::vec3(glm::normalize(d));
        ray.tMin = 0.0f;
    }
}
int surfaceOffsetAxis(const CreateContext& context) {
    if (context.partnerProvides(PluginCategory::Camera, Capability::AxisUp)) return 1;
    if (context.partnerProvides(PluginCategory::Camera, Capability::HemicubeRays) ||
        context.partnerProvides(PluginCategory::Camera, Capability::Hemisphere))
        return 2;
    return 0;
}

}  // namespace pbrt
