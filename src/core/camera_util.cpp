#include "core/camera_util.h"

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
